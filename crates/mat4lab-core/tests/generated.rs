//! The files generated from the core stay in step with it: `web/src/generated.ts`
//! (the loader's lessons, keys and types) is what [`typescript`] writes, and the
//! README's table of option keys names exactly the keys of the option table.
//!
//! `UPDATE_GENERATED=1 cargo test -p mat4lab-core --test generated` writes the
//! generated file again.

// The helpers below are test code too: a missing file is a failed test.
#![allow(clippy::expect_used)]

use std::collections::BTreeSet;
use std::path::PathBuf;

use mat4lab_core::generated::{TYPESCRIPT_PATH, typescript};
use mat4lab_core::lessons::Lesson;
use mat4lab_core::options::table::OPTION_KEYS;

fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the workspace root")
}

#[test]
fn the_loader_contract_is_generated_from_the_core() {
    let path = workspace_root().join(TYPESCRIPT_PATH);
    let want = typescript();
    if std::env::var_os("UPDATE_GENERATED").is_some() {
        std::fs::write(&path, &want).expect("writing the generated file");
    }
    let have = std::fs::read_to_string(&path).unwrap_or_default();
    assert!(
        have == want,
        "{TYPESCRIPT_PATH} is stale (it differs from what the lesson registry and the option \
         table give): run `UPDATE_GENERATED=1 cargo test -p mat4lab-core --test generated`"
    );
}

#[test]
fn the_generated_file_names_every_lesson_and_key() {
    let ts = typescript();
    for lesson in Lesson::ALL {
        assert!(
            ts.contains(&format!(
                "{{ id: \"{}\", title: \"{}\" }}",
                lesson.id(),
                lesson.title()
            )),
            "{lesson:?} is missing from the generated lessons"
        );
    }
    for key in OPTION_KEYS {
        assert!(ts.contains(key.name), "{} is missing", key.name);
    }
    assert!(
        ts.contains("  persist: true,") && ts.contains("  lazy: false,"),
        "{ts}"
    );
}

/// The backticked names in the first cell of each row of the README's
/// "### Option keys" table.
fn readme_keys() -> BTreeSet<String> {
    let readme = std::fs::read_to_string(workspace_root().join("README.md")).expect("README.md");
    let section = readme
        .split("### Option keys")
        .nth(1)
        .expect("a section '### Option keys' in the README");
    let mut keys = BTreeSet::new();
    for line in section.lines().skip_while(|l| !l.starts_with('|')) {
        if !line.starts_with('|') {
            break;
        }
        let first = line.split('|').nth(1).unwrap_or_default();
        for (k, part) in first.split('`').enumerate() {
            if k % 2 == 1 {
                keys.insert(part.to_owned());
            }
        }
    }
    keys
}

#[test]
fn the_readme_table_names_exactly_the_option_keys() {
    let readme = readme_keys();
    let table: BTreeSet<String> = OPTION_KEYS.iter().map(|k| k.name.to_owned()).collect();
    let missing: Vec<_> = table.difference(&readme).collect();
    let unknown: Vec<_> = readme.difference(&table).collect();
    assert!(
        missing.is_empty() && unknown.is_empty(),
        "README.md's option table lacks {missing:?} and names keys that do not exist: {unknown:?}"
    );
}

#[test]
fn the_readme_names_every_lesson_id_in_its_lesson_row() {
    let readme = std::fs::read_to_string(workspace_root().join("README.md")).expect("README.md");
    let row = readme
        .lines()
        .find(|l| l.starts_with("| `lesson` |"))
        .expect("a `lesson` row in the README's option table");
    for lesson in Lesson::ALL {
        assert!(
            row.contains(&format!("\"{}\"", lesson.id())),
            "the README's lesson row lacks \"{}\": {row}",
            lesson.id()
        );
    }
}

#[test]
fn the_newcomers_docs_stay_short() {
    for (file, max) in [("ARCHITECTURE.md", 8 * 1024), ("BENCHMARKS.md", 15 * 1024)] {
        let len = std::fs::metadata(workspace_root().join(file))
            .map(|m| m.len())
            .unwrap_or(u64::MAX);
        assert!(
            len <= max,
            "{file} is {len} bytes, over its {max}: keep it a ten-minute read"
        );
    }
}
