//! The command line: the widget's option keys (`--angle 30deg`, the same parser as
//! the web) plus the desktop's own flags (`--state`, `--screenshot`, …).
//!
//! Parsing is strict: an unknown flag, a missing value, a key given twice or a
//! value the core rejects is an error that names the flag, and nothing runs.

use std::path::PathBuf;

use mat4lab_core::options::{KEYS, Options, short, table as option_table};
use serde_json::Value;

/// The usage text of `--help`: the lesson options come from the core's option
/// table, so a new key is listed with no edit here.
pub fn help() -> String {
    format!(
        "{HELP_HEAD}{}\n{HELP_FLAGS}",
        option_table::cli_help_lines()
    )
}

/// The start of `--help`, before the lesson options.
const HELP_HEAD: &str = "\
mat4lab-desktop: interactive 4x4 transformation matrices

USAGE:
    mat4lab-desktop [--KEY VALUE]... [FLAGS]

LESSON OPTIONS (the same keys and values as the web widget's data-* attributes;
--key=value works too):
";

/// The rest of `--help`: the desktop's own flags.
const HELP_FLAGS: &str = "\
FLAGS:
    --state FILE       start from a saved state (the JSON of File > Save state, or
                       of the web widget's state()); options given after it apply
                       on top
    --save-state FILE  write the state of the given options to FILE; without
                       --screenshot or --window-screenshot, exit there
    --screenshot FILE  render the 3D view offscreen to a PNG and exit without
                       opening a window (works headless; set
                       WGPU_ADAPTER_NAME=llvmpipe to use Mesa's lavapipe)
    --size WxH         size of the --screenshot image (default 1280x720) and of
                       the window (default 1100x700); each side 1 to 8192 pixels
    --no-restore       start fresh: ignore the saved settings and last state
    --window-screenshot FILE
                       open the window, save a PNG of all of it (menu, lesson,
                       view) once it has settled, and exit (needs a display)
    --quit-after-frames N
                       close the window after N frames and print
                       \"rendered N frames\" (for scripts and tests)
    -h, --help         print this help

With no lesson options and no --state, the window reopens the last state
(unless --no-restore). Settings and the last state live in
$XDG_CONFIG_HOME/mat4lab/desktop.json (or ~/.config/mat4lab/desktop.json).

EXAMPLES:
    mat4lab-desktop --lesson axis-angle --axis 0,0,1 --angle 30deg
    mat4lab-desktop --state figure.json --screenshot figure.png --size 1280x720

EXIT STATUS: 0 on success, 2 for a bad command line, 1 when a run fails.
";

/// Largest side of a `--size`, in pixels. 8192² RGBA with 4× MSAA is about
/// 1 GiB of render targets, which is already a lot for lavapipe.
pub const MAX_SIDE_PX: u32 = 8192;

/// The default `--size`.
pub const DEFAULT_SIZE_PX: [u32; 2] = [1280, 720];

/// What the command line asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    /// Print the help and exit.
    Help,
    /// Run (a window, or an offscreen render).
    Run(Box<RunArgs>),
}

/// A parsed command line that runs something.
#[derive(Debug, Clone, PartialEq)]
pub struct RunArgs {
    /// The options from `--state` and the `--KEY VALUE` pairs (defaults otherwise).
    pub options: Options,
    /// True when `--state` or any lesson option was given (then the last state is not restored).
    pub options_given: bool,
    /// `--save-state FILE`.
    pub save_state: Option<PathBuf>,
    /// `--screenshot FILE`.
    pub screenshot: Option<PathBuf>,
    /// `--size WxH`, if given.
    pub size_px: Option<[u32; 2]>,
    /// `--no-restore`.
    pub no_restore: bool,
    /// `--quit-after-frames N`.
    pub quit_after_frames: Option<u64>,
    /// `--window-screenshot FILE`.
    pub window_screenshot: Option<PathBuf>,
}

/// The desktop's own flags that take a value.
const VALUE_FLAGS: [&str; 6] = [
    "state",
    "save-state",
    "screenshot",
    "window-screenshot",
    "size",
    "quit-after-frames",
];

/// Makes text safe to print on a terminal: control characters (escape
/// sequences) are written as `\u{1b}`, and very long text is cut.
pub fn printable(text: &str) -> String {
    short(text, 400)
        .chars()
        .map(|c| {
            if c.is_control() && c != '\n' {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// Parses `WxH` (`1280x720`), each side 1 to [`MAX_SIDE_PX`].
pub fn parse_size(text: &str) -> Result<[u32; 2], String> {
    let bad = || {
        format!(
            "--size expects WIDTHxHEIGHT in pixels, such as 1280x720, got \"{}\"",
            printable(&short(text, 40))
        )
    };
    let (w, h) = text.trim().split_once(['x', 'X']).ok_or_else(bad)?;
    let side = |s: &str| -> Result<u32, String> {
        let s = s.trim();
        if s.is_empty() || !s.chars().all(|c| c.is_ascii_digit()) {
            return Err(bad());
        }
        // Digits only: an overflow is just a very large side.
        let n = s.parse::<u32>().unwrap_or(u32::MAX);
        if n == 0 || n > MAX_SIDE_PX {
            return Err(format!(
                "--size {}: each side must be between 1 and {MAX_SIDE_PX} pixels",
                printable(&short(text, 40))
            ));
        }
        Ok(n)
    };
    Ok([side(w)?, side(h)?])
}

/// Reads a state file strictly (`Options::from_json`), naming the file on error.
pub fn read_state(path: &std::path::Path) -> Result<Options, String> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        format!(
            "cannot read the state file {}: {e}",
            printable(&path.display().to_string())
        )
    })?;
    Options::from_json(&text).map_err(|e| {
        format!(
            "the state file {} is not a valid Mat4 Lab state: {}",
            printable(&path.display().to_string()),
            printable(&e.to_string())
        )
    })
}

/// Parses the arguments (without the program name).
pub fn parse_args(args: &[String]) -> Result<Command, String> {
    if args.iter().any(|a| a == "-h" || a == "--help") {
        return Ok(Command::Help);
    }
    let mut pairs: Vec<(String, Value)> = Vec::new();
    let mut flags: Vec<(String, String)> = Vec::new();
    let mut no_restore = false;
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        let Some(name) = arg.strip_prefix("--") else {
            return Err(format!(
                "unexpected argument '{}'; options look like --angle 30deg (see --help)",
                printable(&short(arg, 40))
            ));
        };
        let (key, inline_value) = match name.split_once('=') {
            Some((k, v)) => (k, Some(v)),
            None => (name, None),
        };
        if key == "no-restore" {
            if inline_value.is_some() {
                return Err("--no-restore takes no value".to_owned());
            }
            no_restore = true;
            continue;
        }
        let known = KEYS.contains(&key) || VALUE_FLAGS.contains(&key);
        if !known {
            return Err(format!(
                "unknown option --{}; lesson options are --{}, and flags are --{}, --no-restore, --help",
                printable(&short(key, 40)),
                KEYS.join(", --"),
                VALUE_FLAGS.join(", --")
            ));
        }
        let value = match inline_value {
            Some(v) => v.to_owned(),
            None => match it.next() {
                // No value starts with "--" (use --key=--value for that); more
                // likely the value was forgotten before the next flag.
                Some(v) if v.starts_with("--") => {
                    return Err(format!(
                        "--{key} needs a value, but {} follows it (see --help)",
                        printable(&short(v, 40))
                    ));
                }
                Some(v) => v.clone(),
                None => return Err(format!("--{key} needs a value (see --help)")),
            },
        };
        let seen = pairs.iter().any(|(k, _)| k == key) || flags.iter().any(|(k, _)| k == key);
        if seen {
            return Err(format!("--{key} is given twice; give it once"));
        }
        if KEYS.contains(&key) {
            pairs.push((key.to_owned(), Value::String(value)));
        } else {
            flags.push((key.to_owned(), value));
        }
    }
    let flag = |name: &str| {
        flags
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    };
    let path_flag = |name: &str| -> Result<Option<PathBuf>, String> {
        match flag(name) {
            Some("") => Err(format!("--{name} needs a file name")),
            Some(p) => Ok(Some(PathBuf::from(p))),
            None => Ok(None),
        }
    };

    let state = path_flag("state")?;
    let mut options = match &state {
        Some(path) => read_state(path)?,
        None => Options::default(),
    };
    options
        .set_all(pairs.iter().map(|(k, v)| (k.as_str(), v)))
        .map_err(|e| printable(&e.to_string()))?;
    if options.needs_seed() {
        // A task drawing random values without --seed: a problem of its own
        // for this run, kept in the saved state.
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let seed = (nanos % u128::from(mat4lab_core::task::MAX_SEED)) as u64;
        options
            .set("seed", &serde_json::json!(seed))
            .map_err(|e| printable(&e.to_string()))?;
    }
    let size_px = flag("size").map(parse_size).transpose()?;
    let quit_after_frames = flag("quit-after-frames")
        .map(|s| match s.trim().parse::<u64>() {
            Ok(n) if n > 0 => Ok(n),
            _ => Err(format!(
                "--quit-after-frames expects a whole number of frames of at least 1, got \"{}\"",
                printable(&short(s, 40))
            )),
        })
        .transpose()?;
    let screenshot = path_flag("screenshot")?;
    let window_screenshot = path_flag("window-screenshot")?;
    if screenshot.is_some() && (quit_after_frames.is_some() || window_screenshot.is_some()) {
        return Err(
            "--quit-after-frames and --window-screenshot are for the window; --screenshot opens none"
                .to_owned(),
        );
    }
    Ok(Command::Run(Box::new(RunArgs {
        options,
        options_given: state.is_some() || !pairs.is_empty(),
        save_state: path_flag("save-state")?,
        screenshot,
        size_px,
        no_restore,
        quit_after_frames,
        window_screenshot,
    })))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(list: &[&str]) -> Vec<String> {
        list.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn help_lists_every_lesson_option_of_the_table_wrapped_at_80_columns() {
        let help = help();
        for key in KEYS.iter() {
            assert!(
                help.contains(&format!("\n    --{key} ")),
                "--help lacks --{key}:\n{help}"
            );
        }
        assert!(help.contains("--state FILE") && help.contains("EXIT STATUS"));
        for line in option_table::cli_help_lines().lines() {
            assert!(line.chars().count() <= 80, "a line over 80 columns: {line}");
        }
    }

    fn run(list: &[&str]) -> RunArgs {
        match parse_args(&args(list)) {
            Ok(Command::Run(r)) => *r,
            other => panic!("expected a run: {other:?}"),
        }
    }

    fn err(list: &[&str]) -> String {
        parse_args(&args(list)).expect_err("a bad command line")
    }

    #[test]
    fn good_arguments_set_options() {
        let r = run(&["--lesson", "axis-angle", "--axis", "0,0,1", "--angle=30deg"]);
        mat4lab_core::assert_approx_eq!(r.options.angle_rad, std::f64::consts::FRAC_PI_6);
        assert!(r.options_given);
        let r = run(&["--screenshot", "a.png", "--size", "640x480", "--no-restore"]);
        assert_eq!(r.size_px, Some([640, 480]));
        assert_eq!(r.screenshot, Some(PathBuf::from("a.png")));
        assert!(r.no_restore && !r.options_given);
        assert_eq!(
            parse_args(&args(&["--angle", "x", "-h"])),
            Ok(Command::Help)
        );
    }

    #[test]
    fn a_task_that_draws_gets_a_seed_and_keeps_a_given_one() {
        let task =
            r#"{"prompt": "Write M.", "mode": "entries", "random": {"angle": ["10deg", "20deg"]}}"#;
        let r = run(&["--task", task]);
        assert!(r.options.seed.is_some() && !r.options.needs_seed());
        let r = run(&["--seed", "7", "--task", task]);
        assert_eq!(r.options.seed, Some(7));
        let e = err(&["--task", r#"{"prompt": "p", "mode": "guess"}"#]);
        assert!(
            e.contains("option 'task'") && e.contains("unknown mode"),
            "{e}"
        );
    }

    #[test]
    fn bad_arguments_name_what_was_wrong() {
        for (list, needle) in [
            (&["--angle", "thirty"][..], "'angle'"),
            (&["--colour", "red"], "unknown option --colour"),
            (&["--axis"], "needs a value"),
            (
                &["--axis", "--angle", "1"],
                "needs a value, but --angle follows",
            ),
            (&["axis"], "unexpected argument"),
            (&["--axis", "0 0 0"], "length"),
            (&["--angle", "1", "--angle", "2"], "given twice"),
            (&["--size", "0x0"], "between 1 and 8192"),
            (&["--size", "99999x1"], "between 1 and 8192"),
            (&["--size", "abc"], "WIDTHxHEIGHT"),
            (&["--size", "-1x5"], "WIDTHxHEIGHT"),
            (&["--quit-after-frames", "0"], "at least 1"),
            (&["--no-restore=yes"], "takes no value"),
            (&["--screenshot", ""], "needs a file name"),
        ] {
            let e = err(list);
            assert!(e.contains(needle), "{list:?}: {e}");
        }
    }

    #[test]
    fn control_characters_are_escaped() {
        let e = err(&["--lesson", "\u{1b}[31mred"]);
        assert!(!e.contains('\u{1b}') && e.contains("\\u{1b}"), "{e}");
    }
}
