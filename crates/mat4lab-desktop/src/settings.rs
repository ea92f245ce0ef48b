//! Settings and the last state, kept between runs in one JSON file:
//! `$XDG_CONFIG_HOME/mat4lab/desktop.json`, or `~/.config/mat4lab/desktop.json`
//! (on Windows `%APPDATA%\mat4lab\desktop.json`).
//!
//! The file is written on exit and on every save. Reading it never fails the
//! app: a missing file means defaults, and a corrupt one is reported (the caller
//! shows the message) and ignored, then overwritten on the next write.

use std::path::{Path, PathBuf};

use anyhow::Context as _;
use mat4lab_core::options::Options;
use serde_json::{Map, Value, json};

/// The file's format version, written as `"version"`.
const VERSION: u64 = 1;

/// What persists between runs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Settings {
    /// Presentation mode (large fonts and full screen).
    pub presentation: bool,
    /// The options on screen when the app last closed or saved.
    pub last_state: Option<Options>,
    /// The last state file opened or saved (offered again by the file dialogs).
    pub last_state_file: Option<PathBuf>,
    /// The last PNG exported (offered again by the export dialogs).
    pub last_png_file: Option<PathBuf>,
    /// The report of a bug that closed the app last time (shown once on the next start).
    pub last_crash: Option<String>,
}

/// The settings file's path, or `None` when no configuration folder is known:
/// `XDG_CONFIG_HOME`, else `HOME/.config`, and on Windows `%APPDATA%` (where
/// `HOME` is usually not set).
pub fn settings_path() -> Option<PathBuf> {
    let non_empty = |var: &str| std::env::var_os(var).filter(|v| !v.is_empty());
    let config = if cfg!(windows) {
        PathBuf::from(non_empty("APPDATA")?)
    } else {
        match non_empty("XDG_CONFIG_HOME") {
            Some(dir) => PathBuf::from(dir),
            None => PathBuf::from(non_empty("HOME")?).join(".config"),
        }
    };
    Some(config.join("mat4lab").join("desktop.json"))
}

impl Settings {
    /// Reads the settings from JSON text; errors say what is wrong with the text.
    pub fn from_json(text: &str) -> Result<Self, String> {
        let value: Value =
            serde_json::from_str(text).map_err(|e| format!("it is not valid JSON ({e})"))?;
        let Value::Object(map) = value else {
            return Err("it is not a JSON object".to_owned());
        };
        let mut settings = Self::default();
        match map.get("version") {
            Some(Value::Number(n)) if n.as_u64() == Some(VERSION) => {}
            other => {
                return Err(format!(
                    "it has version {}, this app reads version {VERSION}",
                    other.map_or("(none)".to_owned(), Value::to_string)
                ));
            }
        }
        match map.get("presentation") {
            None => {}
            Some(Value::Bool(b)) => settings.presentation = *b,
            Some(_) => return Err("\"presentation\" must be true or false".to_owned()),
        }
        match map.get("last_state") {
            None | Some(Value::Null) => {}
            Some(state) => {
                let options = Options::from_json(&state.to_string())
                    .map_err(|e| format!("its last state is not valid: {e}"))?;
                settings.last_state = Some(options);
            }
        }
        let path = |key: &str| -> Result<Option<PathBuf>, String> {
            match map.get(key) {
                None | Some(Value::Null) => Ok(None),
                Some(Value::String(s)) if !s.is_empty() => Ok(Some(PathBuf::from(s))),
                Some(_) => Err(format!("\"{key}\" must be a file name")),
            }
        };
        settings.last_state_file = path("last_state_file")?;
        settings.last_png_file = path("last_png_file")?;
        match map.get("last_crash") {
            None | Some(Value::Null) => {}
            Some(Value::String(s)) => settings.last_crash = Some(s.clone()),
            Some(_) => return Err("\"last_crash\" must be a text".to_owned()),
        }
        Ok(settings)
    }

    /// The settings as JSON.
    pub fn to_json(&self) -> Value {
        let mut map = Map::new();
        map.insert("version".into(), json!(VERSION));
        map.insert("presentation".into(), json!(self.presentation));
        map.insert(
            "last_state".into(),
            self.last_state
                .as_ref()
                .map_or(Value::Null, Options::to_json),
        );
        let path = |p: &Option<PathBuf>| {
            p.as_ref()
                .map_or(Value::Null, |p| json!(p.display().to_string()))
        };
        map.insert("last_state_file".into(), path(&self.last_state_file));
        map.insert("last_png_file".into(), path(&self.last_png_file));
        map.insert(
            "last_crash".into(),
            self.last_crash.as_ref().map_or(Value::Null, |s| json!(s)),
        );
        Value::Object(map)
    }

    /// Loads the settings from `path`: defaults when the file does not exist,
    /// and defaults plus the reason when it cannot be read or is corrupt.
    pub fn load(path: &Path) -> (Self, Option<String>) {
        let text = match std::fs::read_to_string(path) {
            Ok(text) => text,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return (Self::default(), None),
            Err(e) => {
                return (
                    Self::default(),
                    Some(format!(
                        "ignoring the settings file {}: cannot read it ({e})",
                        path.display()
                    )),
                );
            }
        };
        match Self::from_json(&text) {
            Ok(settings) => (settings, None),
            Err(why) => (
                Self::default(),
                Some(format!(
                    "ignoring the settings file {}: {why}; it will be rewritten",
                    path.display()
                )),
            ),
        }
    }

    /// Writes the settings to `path` (through a temporary file and a rename, so
    /// a crash mid-write leaves the old file whole), creating its directory.
    pub fn save(&self, path: &Path) -> anyhow::Result<()> {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)
                .with_context(|| format!("creating the settings directory {}", dir.display()))?;
        }
        let text = serde_json::to_string_pretty(&self.to_json())?;
        let tmp = path.with_extension("json.tmp");
        std::fs::write(&tmp, text + "\n")
            .with_context(|| format!("writing the settings file {}", tmp.display()))?;
        std::fs::rename(&tmp, path)
            .with_context(|| format!("replacing the settings file {}", path.display()))?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips() {
        let mut options = Options::default();
        options
            .set("lesson", &json!("basis"))
            .expect("a valid lesson");
        let settings = Settings {
            presentation: true,
            last_state: Some(options),
            last_state_file: Some(PathBuf::from("/tmp/a.json")),
            last_png_file: None,
            last_crash: Some("a bug (at src/x.rs:1)".to_owned()),
        };
        let back = Settings::from_json(&settings.to_json().to_string());
        assert_eq!(back, Ok(settings));
    }

    #[test]
    fn corrupt_files_say_why() {
        for (text, needle) in [
            ("{not json", "not valid JSON"),
            ("[1]", "not a JSON object"),
            ("{}", "version"),
            (r#"{"version": 1, "presentation": 3}"#, "presentation"),
            (
                r#"{"version": 1, "last_state": {"lesson": "trig"}}"#,
                "last state",
            ),
            (r#"{"version": 1, "last_state_file": 7}"#, "file name"),
            (r#"{"version": 1, "last_crash": 7}"#, "last_crash"),
        ] {
            let e = Settings::from_json(text).expect_err(text);
            assert!(e.contains(needle), "{text}: {e}");
        }
    }

    #[test]
    fn load_reports_and_ignores() {
        let dir = std::env::temp_dir().join(format!("mat4lab-settings-{}", std::process::id()));
        let path = dir.join("mat4lab").join("desktop.json");
        assert_eq!(Settings::load(&path), (Settings::default(), None));
        let settings = Settings {
            presentation: true,
            ..Settings::default()
        };
        settings.save(&path).expect("write");
        assert_eq!(Settings::load(&path), (settings, None));
        std::fs::write(&path, "\u{0}garbage").expect("write");
        let (loaded, why) = Settings::load(&path);
        assert_eq!(loaded, Settings::default());
        assert!(why.is_some_and(|w| w.contains("ignoring")));
        std::fs::remove_dir_all(&dir).ok();
    }
}
