//! # mat4lab-desktop
//!
//! The native Mat4 Lab: the same [`mat4lab_ui::Mat4LabApp`] as the web, in a window
//! through eframe and wgpu. A thin shell: it parses the command line into
//! [`mat4lab_core::options::Options`] (the same keys and parser as the web) and runs
//! the app. Depends on ui (everything on screen), core (options), eframe (window).

use std::process::ExitCode;

use mat4lab_core::options::{KEYS, Options};
use serde_json::Value;

const HELP: &str = "\
mat4lab-desktop: interactive 4x4 transformation matrices

USAGE:
    mat4lab-desktop [--KEY VALUE]...

OPTIONS (the same keys and values as the web widget's data-* attributes):
    --lesson ID        multiply, homogeneous, inverse, basis, axis-angle, explore
    --axis \"X Y Z\"     rotation axis, any non-zero length (e.g. 0,0,1)
    --angle A          30deg, 30°, pi/6 or radians (0.5236)
    --translation V    e.g. \"1 2 0\"
    --m ROWS, --n ROWS 4x4 matrices, rows split by ';'
    --vector V         4 numbers
    --u/--v/--a/--b V  the basis lesson's vectors
    --steps JSON       the explore lesson's steps
    --theme T          auto, light or dark
    --animate B        true or false
    --editable B       true or false
    --panels LIST      some of matrix view text checks
    -h, --help         print this help

Example:
    mat4lab-desktop --lesson axis-angle --axis 0,0,1 --angle 30deg
";

/// Parses `--key value` pairs strictly into options.
fn parse_args(args: &[String]) -> Result<Options, String> {
    let mut pairs: Vec<(String, Value)> = Vec::new();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let Some(key) = arg.strip_prefix("--") else {
            return Err(format!(
                "unexpected argument '{}'; options look like --angle 30deg (see --help)",
                mat4lab_core::options::short(arg, 40)
            ));
        };
        let (key, value) = match key.split_once('=') {
            Some((k, v)) => (k.to_owned(), v.to_owned()),
            None => {
                let Some(v) = it.next() else {
                    return Err(format!("--{key} needs a value (see --help)"));
                };
                (key.to_owned(), v.clone())
            }
        };
        if !KEYS.contains(&key.as_str()) {
            return Err(format!(
                "unknown option --{}; known options are --{}",
                mat4lab_core::options::short(&key, 40),
                KEYS.join(", --")
            ));
        }
        pairs.push((key, Value::String(value)));
    }
    let mut options = Options::default();
    options
        .set_all(pairs.iter().map(|(k, v)| (k.as_str(), v)))
        .map_err(|e| e.to_string())?;
    Ok(options)
}

fn main() -> ExitCode {
    env_logger::init();
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "-h" || a == "--help") {
        print!("{HELP}");
        return ExitCode::SUCCESS;
    }
    let options = match parse_args(&args) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("mat4lab-desktop: {e}");
            return ExitCode::from(2);
        }
    };
    let native_options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("Mat4 Lab")
            .with_inner_size([1100.0, 700.0])
            .with_min_inner_size([600.0, 400.0]),
        ..Default::default()
    };
    let result = eframe::run_native(
        "Mat4 Lab",
        native_options,
        Box::new(move |cc| Ok(Box::new(mat4lab_ui::Mat4LabApp::new(cc, options, Vec::new())))),
    );
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("mat4lab-desktop: could not start: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn good_arguments_set_options() {
        let o = parse_args(&args(&["--lesson", "axis-angle", "--axis", "0,0,1", "--angle=30deg"]))
            .expect("valid");
        mat4lab_core::assert_approx_eq!(o.angle_rad, std::f64::consts::FRAC_PI_6);
    }

    #[test]
    fn bad_arguments_name_what_was_wrong() {
        let e = parse_args(&args(&["--angle", "thirty"])).unwrap_err();
        assert!(e.contains("'angle'"), "{e}");
        let e = parse_args(&args(&["--colour", "red"])).unwrap_err();
        assert!(e.contains("unknown option --colour"), "{e}");
        let e = parse_args(&args(&["--axis"])).unwrap_err();
        assert!(e.contains("needs a value"), "{e}");
        let e = parse_args(&args(&["axis"])).unwrap_err();
        assert!(e.contains("unexpected argument"), "{e}");
        let e = parse_args(&args(&["--axis", "0 0 0"])).unwrap_err();
        assert!(e.contains("length"), "{e}");
    }
}
