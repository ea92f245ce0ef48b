//! `cargo xtask dist-desktop`: the release binaries an instructor can copy to
//! another Linux machine or to a Windows PC.
//!
//! Builds `mat4lab-desktop` with the release profile (fat LTO, one codegen unit),
//! strips it, and copies it to `dist-desktop/` with a README, the licenses and
//! the third-party notices (which the Settings menu names). The binary links
//! only libc, libm and libgcc_s; Vulkan, X11 and Wayland are opened at run time,
//! so any desktop Linux with a GPU driver (or Mesa's lavapipe) runs it.
//!
//! Then cross-builds `mat4lab-desktop.exe` for x86_64 Windows
//! ([`WINDOWS_TARGET`], linked by Debian's mingw-w64, the target added through
//! rustup and the package installed when missing) and zips it with a README,
//! the licenses and the same notices (they list the Windows-only crates too) as
//! `dist-desktop/mat4lab-desktop-<version>-windows-x86_64.zip`, one folder
//! `mat4lab-desktop/` to unpack anywhere. The `.exe` is a console-subsystem
//! program: run from `cmd.exe` or PowerShell, `--help` prints there and the
//! exit status reaches `%ERRORLEVEL%`; started from Explorer, Windows opens a
//! console beside the window (where the log goes). It imports only DLLs that
//! every Windows has (the C runtime is linked in statically).
//!
//! [`windows_smoke_step`], a step of `cargo xtask test`, builds the same
//! program with a light profile (no optimization, no debuginfo: a clean build
//! in under half the CPU time of the release one on 2 cores, and the same
//! command-line code), zips it the same way, unpacks the zip and runs the
//! `.exe` under Debian's wine ([`smoke_zip`]): `--help` must exit 0 with the
//! help on stdout, and a bad argument must exit 2 naming the argument.
//! `dist-desktop` runs the same checks on the shipped zip when wine is there.

use std::io::{Read as _, Write as _};
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode, Stdio};
use std::time::{Duration, Instant};

use anyhow::{Context as _, bail};

use crate::process::{cargo, cmd, compile_step, is_root, target_dir, workspace_root};

/// The Rust target of the Windows build (mingw-w64's ABI: it links on Linux
/// with Debian's cross gcc, no Windows SDK needed).
pub const WINDOWS_TARGET: &str = "x86_64-pc-windows-gnu";

/// The Windows program's file name, in the zip and in cargo's target dir.
const EXE: &str = "mat4lab-desktop.exe";

/// The zip's top folder.
const ZIP_FOLDER: &str = "mat4lab-desktop";

/// The Debian package with the linker of [`WINDOWS_TARGET`] (the default linker
/// rustc calls for it, `x86_64-w64-mingw32-gcc`), and how it is detected.
const MINGW: (&str, &str) = ("gcc-mingw-w64-x86-64", "/usr/bin/x86_64-w64-mingw32-gcc");

/// The Debian package that runs 64-bit Windows programs (the smoke test's),
/// and its loader: run directly, not through the `wine` wrapper script (which
/// is another package and only picks this loader when there is no 32-bit wine).
const WINE: (&str, &str) = ("wine64", "/usr/lib/wine/wine64");

/// The wine64 package's server (one per prefix).
const WINESERVER: &str = "/usr/lib/wine/wineserver64";

/// How long one run under wine may take (a fresh prefix is made in about 10 s).
const WINE_TIMEOUT: Duration = Duration::from_secs(180);

/// The argument the smoke test passes to get the usage error.
const BAD_ARGUMENT: &str = "--no-such-option";

/// Builds, strips and copies the desktop binary into `dist-desktop/`, then the
/// Windows zip beside it.
pub fn dist_desktop() -> anyhow::Result<ExitCode> {
    let root = workspace_root();
    let status = Command::new(cargo())
        .current_dir(&root)
        .args(["build", "--release", "-p", "mat4lab-desktop"])
        .status()
        .context("running cargo build --release -p mat4lab-desktop")?;
    if !status.success() {
        bail!("cargo build --release -p mat4lab-desktop failed");
    }
    let built = target_dir().join("release").join("mat4lab-desktop");
    let out_dir = root.join("dist-desktop");
    std::fs::create_dir_all(&out_dir).with_context(|| format!("creating {}", out_dir.display()))?;
    let out = out_dir.join("mat4lab-desktop");
    std::fs::copy(&built, &out)
        .with_context(|| format!("copying {} to {}", built.display(), out.display()))?;
    // `strip` is in binutils on every Debian with a compiler; without it the
    // binary is only larger, so a failure is reported, not fatal.
    match Command::new("strip").arg(&out).status() {
        Ok(s) if s.success() => {}
        _ => eprintln!("note: `strip` failed or is missing; the binary keeps its symbols"),
    }
    std::fs::write(
        out_dir.join("README.txt"),
        "Mat4 Lab desktop\n\n\
         Copy mat4lab-desktop to any x86_64 Linux with a Vulkan or GL driver (Mesa's\n\
         lavapipe works: apt-get install mesa-vulkan-drivers) and run it:\n\n    \
         ./mat4lab-desktop --lesson axis-angle --axis 0,0,1 --angle 30deg\n\n\
         ./mat4lab-desktop --help lists every option, --screenshot out.png renders\n\
         a figure without opening a window.\n\n\
         Mat4 Lab is licensed under MIT OR Apache-2.0 (LICENSE-MIT, LICENSE-APACHE);\n\
         THIRD-PARTY-NOTICES.html lists the libraries and fonts inside it and their licenses.\n",
    )
    .context("writing dist-desktop/README.txt")?;
    crate::notices::ship(&out_dir)?;
    let bytes = std::fs::metadata(&out).map(|m| m.len()).unwrap_or(0);
    println!("wrote {} ({bytes} bytes)", out.display());

    let exe = build_windows(&root, WindowsProfile::Release)?;
    let zip = zip_windows(&exe, &out_dir)?;
    println!(
        "wrote {} ({} bytes; {EXE} {} bytes)",
        zip.display(),
        file_len(&zip),
        exe_len_in_zip(&zip)?
    );
    // The shipped zip itself under wine, when wine is here (seconds); the test
    // step installs it and runs the same checks on its own build.
    if Path::new(WINE.1).exists() {
        let note = smoke_zip(&zip, &target_dir().join("windows-smoke-release"))?;
        println!("xtask dist-desktop: under wine: {note}");
    } else {
        println!(
            "xtask dist-desktop: {} is not installed, so the zip was not run \
             (`cargo xtask test-windows` installs it and runs its own build)",
            WINE.0
        );
    }
    Ok(ExitCode::SUCCESS)
}

/// The cargo profile of a Windows build.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WindowsProfile {
    /// What ships: `release` (fat LTO, one codegen unit).
    Release,
    /// The smoke test's: `windows-smoke`, the dev profile with no
    /// optimization and no debuginfo for any crate, defined on cargo's command
    /// line ([`SMOKE_PROFILE`]). Measured clean on 2 busy cores: 4.6 min wall
    /// and 198 s of CPU, against release's 10.9 min and 486 s, and dev's
    /// (dependencies at opt-level 1) 12.4 min and about 570 s. The same
    /// command-line code; it is never shipped.
    Smoke,
}

/// The `--config` settings that define the `windows-smoke` profile.
const SMOKE_PROFILE: [&str; 5] = [
    "profile.windows-smoke.inherits=\"dev\"",
    "profile.windows-smoke.opt-level=0",
    "profile.windows-smoke.debug=false",
    "profile.windows-smoke.package.\"*\".opt-level=0",
    "profile.windows-smoke.package.\"*\".debug=false",
];

impl WindowsProfile {
    /// `--profile`'s value.
    fn name(self) -> &'static str {
        match self {
            Self::Release => "release",
            Self::Smoke => "windows-smoke",
        }
    }

    /// Its folder under `target/<triple>/`.
    fn dir(self) -> &'static str {
        match self {
            Self::Release => "release",
            Self::Smoke => "windows-smoke",
        }
    }
}

/// Cross-builds `mat4lab-desktop.exe` with `profile` (adding the target and
/// installing mingw-w64 when missing); its path in the target dir.
pub fn build_windows(root: &Path, profile: WindowsProfile) -> anyhow::Result<PathBuf> {
    ensure_windows_target()?;
    ensure_package(MINGW)?;
    let started = Instant::now();
    let mut build = Command::new(cargo());
    build.current_dir(root).arg("build");
    if profile == WindowsProfile::Smoke {
        for setting in SMOKE_PROFILE {
            build.args(["--config", setting]);
        }
    }
    build.args([
        "--locked",
        "--profile",
        profile.name(),
        "-p",
        "mat4lab-desktop",
        "--target",
        WINDOWS_TARGET,
    ]);
    compile_step(&mut build)?;
    let exe = target_dir()
        .join(WINDOWS_TARGET)
        .join(profile.dir())
        .join(EXE);
    if !exe.is_file() {
        bail!("cargo built no {}", exe.display());
    }
    println!(
        "xtask dist-desktop: {WINDOWS_TARGET} ({}) built in {:.0} s",
        profile.name(),
        started.elapsed().as_secs_f64()
    );
    Ok(exe)
}

/// Writes `out_dir/mat4lab-desktop-<version>-windows-x86_64.zip`: the stripped
/// `exe`, a README, the licenses and the notices under `mat4lab-desktop/`,
/// deflated and dated 1980-01-01 (the same bytes for the same files).
pub fn zip_windows(exe: &Path, out_dir: &Path) -> anyhow::Result<PathBuf> {
    let stage = out_dir.join("windows-stage");
    if stage.exists() {
        std::fs::remove_dir_all(&stage).with_context(|| format!("removing {}", stage.display()))?;
    }
    std::fs::create_dir_all(&stage).with_context(|| format!("creating {}", stage.display()))?;
    let staged_exe = stage.join(EXE);
    std::fs::copy(exe, &staged_exe)
        .with_context(|| format!("copying {} to {}", exe.display(), staged_exe.display()))?;
    // mingw-w64's strip (binutils-mingw-w64, which the gcc package depends on).
    match Command::new("x86_64-w64-mingw32-strip")
        .arg(&staged_exe)
        .status()
    {
        Ok(s) if s.success() => {}
        _ => eprintln!(
            "note: `x86_64-w64-mingw32-strip` failed or is missing; the .exe keeps its symbols"
        ),
    }
    // CRLF: what Notepad and every Windows editor expect.
    std::fs::write(
        stage.join("README.txt"),
        WINDOWS_README.replace('\n', "\r\n"),
    )
    .context("writing the Windows README.txt")?;
    crate::notices::ship(&stage)?;
    let mut files = vec![EXE.to_owned(), "README.txt".to_owned()];
    files.extend(crate::notices::LICENSES.iter().map(|l| (*l).to_owned()));
    files.push(crate::notices::FILE_NAME.to_owned());

    let version = env!("CARGO_PKG_VERSION");
    let zip = out_dir.join(format!("mat4lab-desktop-{version}-windows-x86_64.zip"));
    let file =
        std::fs::File::create(&zip).with_context(|| format!("creating {}", zip.display()))?;
    let mut w = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    w.add_directory(format!("{ZIP_FOLDER}/"), options.unix_permissions(0o755))?;
    for f in &files {
        let bytes = std::fs::read(stage.join(f)).with_context(|| format!("reading {f}"))?;
        let mode = if f == EXE { 0o755 } else { 0o644 };
        w.start_file(format!("{ZIP_FOLDER}/{f}"), options.unix_permissions(mode))?;
        w.write_all(&bytes)?;
    }
    w.finish()?;
    std::fs::remove_dir_all(&stage).with_context(|| format!("removing {}", stage.display()))?;
    Ok(zip)
}

/// The README in the Windows zip.
const WINDOWS_README: &str = "Mat4 Lab desktop for Windows (x86_64)\n\n\
Unpack the folder anywhere and double-click mat4lab-desktop.exe, or run it from\n\
cmd.exe or PowerShell (it opens a console beside the window when started from\n\
Explorer; the console shows its log):\n\n    \
mat4lab-desktop.exe --lesson axis-angle --axis 0,0,1 --angle 30deg\n\n\
mat4lab-desktop.exe --help lists every option, --screenshot out.png renders a\n\
figure without opening a window. It draws with Direct3D 12, Vulkan or OpenGL,\n\
whichever the graphics driver offers; it needs no installer and no other files.\n\n\
Mat4 Lab is licensed under MIT OR Apache-2.0 (LICENSE-MIT, LICENSE-APACHE);\n\
THIRD-PARTY-NOTICES.html lists the libraries and fonts inside it and their licenses.\n";

/// The size of the `.exe` inside `zip`.
fn exe_len_in_zip(zip: &Path) -> anyhow::Result<usize> {
    let name = format!("{ZIP_FOLDER}/{EXE}");
    Ok(crate::package::zip_files(zip)?
        .into_iter()
        .find(|(n, _)| *n == name)
        .map_or(0, |(_, bytes)| bytes.len()))
}

fn file_len(path: &Path) -> u64 {
    std::fs::metadata(path).map_or(0, |m| m.len())
}

/// The step of `cargo xtask test` (and `cargo xtask test-windows`): the
/// Windows program built with the light `windows-smoke` profile, zipped as
/// `dist-desktop` zips it, then [`smoke_zip`].
pub fn windows_smoke_step() -> anyhow::Result<String> {
    let root = workspace_root();
    let exe = build_windows(&root, WindowsProfile::Smoke)?;
    let scratch = target_dir().join("windows-smoke");
    if scratch.exists() {
        std::fs::remove_dir_all(&scratch)
            .with_context(|| format!("removing {}", scratch.display()))?;
    }
    std::fs::create_dir_all(&scratch)?;
    let zip = zip_windows(&exe, &scratch)?;
    ensure_package(WINE)?;
    smoke_zip(&zip, &scratch.join("run"))
}

/// `zip` unpacked into `scratch` (made anew) as a user would, its files and
/// notices checked, the `.exe`'s DLL imports checked, and the `.exe` run
/// under wine with `--help` (exit 0, the help on stdout) and with a bad
/// argument (exit 2, the argument named on stderr); a note of what it showed.
pub fn smoke_zip(zip: &Path, scratch: &Path) -> anyhow::Result<String> {
    if scratch.exists() {
        std::fs::remove_dir_all(scratch)
            .with_context(|| format!("removing {}", scratch.display()))?;
    }
    std::fs::create_dir_all(scratch)?;
    let zip_bytes = file_len(zip);

    // Unpacked as a user would, and the files checked.
    let unpacked = scratch.join("unpacked");
    let mut names = Vec::new();
    for (name, bytes) in crate::package::zip_files(zip)? {
        let path = unpacked.join(&name);
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        std::fs::write(&path, bytes).with_context(|| format!("unpacking {name}"))?;
        names.push(name);
    }
    let mut expected: Vec<String> = [EXE, "README.txt", crate::notices::FILE_NAME]
        .into_iter()
        .chain(crate::notices::LICENSES)
        .map(|f| format!("{ZIP_FOLDER}/{f}"))
        .collect();
    expected.sort();
    names.sort();
    if names != expected {
        bail!("the Windows zip holds {names:?}, not {expected:?}");
    }
    let notices =
        std::fs::read_to_string(unpacked.join(ZIP_FOLDER).join(crate::notices::FILE_NAME))?;
    for windows_only in ["windows-sys ", "clipboard-win "] {
        if !notices.contains(windows_only) {
            bail!("the notices in the Windows zip do not list {windows_only}(a crate of the .exe)");
        }
    }
    let exe = unpacked.join(ZIP_FOLDER).join(EXE);
    let exe_bytes = file_len(&exe);
    let (subsystem, dlls) = pe_facts(&exe)?;

    let prefix = scratch.join("wineprefix");
    // The prefix first, on its own: wineboot's own messages (a 64-bit-only wine
    // has no syswow64) stay out of the runs below.
    let boot_started = Instant::now();
    let boot = wine(&prefix, scratch, "wineboot", &["--init"])?;
    if boot.code != Some(0) {
        bail!(
            "wine could not make a prefix (wineboot --init exited {:?}): {}",
            boot.code,
            boot.stderr.trim()
        );
    }
    let boot_seconds = boot_started.elapsed().as_secs_f64();
    let shim = prng_shim(&prefix, scratch)?;
    let exe_arg = exe.to_string_lossy().into_owned();

    let help = wine(&prefix, scratch, &exe_arg, &["--help"])?;
    if help.code != Some(0) || !help.stdout.contains("USAGE:") || !help.stdout.contains("--lesson")
    {
        // 53: wine's loader gave up (an import it lacks), before main.
        let hint = if help.code == Some(53) {
            " (wine could not load it: WINEDEBUG=err+module names the missing DLL)"
        } else {
            ""
        };
        bail!(
            "`{EXE} --help` under wine exited {:?}{hint}; stdout: {:?}; stderr: {:?}",
            help.code,
            first_chars(&help.stdout),
            first_chars(&help.stderr)
        );
    }
    let bad = wine(&prefix, scratch, &exe_arg, &[BAD_ARGUMENT])?;
    if bad.code != Some(2) || !bad.stderr.contains(BAD_ARGUMENT) {
        bail!(
            "`{EXE} {BAD_ARGUMENT}` under wine exited {:?} (wanted 2); stderr: {:?}",
            bad.code,
            first_chars(&bad.stderr)
        );
    }
    // Let this prefix's wineserver end (it lingers a few seconds after the last program).
    let _ = Command::new(WINESERVER)
        .arg("-w")
        .env("WINEPREFIX", &prefix)
        .status();
    let help_first = help
        .stdout
        .lines()
        .next()
        .unwrap_or_default()
        .trim()
        .to_owned();
    let bad_line = bad
        .stderr
        .lines()
        .find(|l| l.contains(BAD_ARGUMENT))
        .unwrap_or_default()
        .trim();
    let bad_line: String = match bad_line.char_indices().nth(72) {
        Some((at, _)) => format!("{}…", &bad_line[..at]),
        None => bad_line.to_owned(),
    };
    Ok(format!(
        "{EXE} {exe_bytes} B (stripped; {subsystem}; imports {}), zip {zip_bytes} B; \
         wine prefix {boot_seconds:.0} s{shim}; --help: exit 0, {} lines on stdout (\"{help_first}\"); \
         {BAD_ARGUMENT}: exit 2, \"{bad_line}\"",
        dlls.join(" "),
        help.stdout.lines().count(),
    ))
}

/// The C source of [`prng_shim`]'s DLL: `ProcessPrng` over `RtlGenRandom`.
const PRNG_SHIM_C: &str = "\
#include <windows.h>
BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length); /* RtlGenRandom */
__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG n = length > 0x10000000 ? 0x10000000 : (ULONG)length;
        if (!SystemFunction036(data, n)) return FALSE;
        data += n;
        length -= n;
    }
    return TRUE;
}
";

/// Rust's standard library (for Windows 10 and later) imports `ProcessPrng`
/// from `bcryptprimitives.dll`, which every Windows since 8 has and wine
/// only since 9: with Debian 12's wine 8.0 the program would not load (exit
/// 53, "bcryptprimitives.dll not found"). When the prefix lacks the DLL, a
/// stand-in compiled by mingw-w64 from [`PRNG_SHIM_C`] goes into the prefix's
/// `system32` (the zip is not changed); the note for the summary says so.
fn prng_shim(prefix: &Path, scratch: &Path) -> anyhow::Result<String> {
    let system32 = prefix.join("drive_c").join("windows").join("system32");
    let dll = system32.join("bcryptprimitives.dll");
    if dll.exists() {
        return Ok(String::new());
    }
    let source = scratch.join("bcryptprimitives.c");
    std::fs::write(&source, PRNG_SHIM_C)?;
    cmd(Command::new(MINGW.1)
        .args(["-shared", "-O2", "-s", "-o"])
        .arg(&dll)
        .arg(&source)
        .arg("-ladvapi32"))
    .context("compiling the bcryptprimitives.dll stand-in for wine")?;
    Ok(" (+ a bcryptprimitives.dll stand-in: this wine has none)".to_owned())
}

/// The first 600 characters of a program's output, for an error.
fn first_chars(text: &str) -> String {
    text.chars().take(600).collect()
}

/// The PE subsystem and the imported DLLs of `exe` (mingw-w64's objdump); an
/// error when it imports a DLL that a plain Windows lacks (mingw-w64's own
/// runtime DLLs, `lib*.dll`), which wine would not find either.
fn pe_facts(exe: &Path) -> anyhow::Result<(String, Vec<String>)> {
    let out = Command::new("x86_64-w64-mingw32-objdump")
        .arg("-p")
        .arg(exe)
        .output()
        .context("running x86_64-w64-mingw32-objdump -p")?;
    if !out.status.success() {
        bail!("x86_64-w64-mingw32-objdump -p {} failed", exe.display());
    }
    pe_summary(&String::from_utf8_lossy(&out.stdout))
}

/// The subsystem and the DLLs (once each, sorted) of `objdump -p`'s text; an
/// error naming mingw-w64's runtime DLLs when it imports any.
fn pe_summary(text: &str) -> anyhow::Result<(String, Vec<String>)> {
    let subsystem = text
        .lines()
        .find_map(|l| l.trim().strip_prefix("Subsystem"))
        .map(|s| {
            s.split_once('(')
                .map_or(s, |(_, name)| name.trim_end_matches(')'))
                .trim()
                .to_owned()
        })
        .unwrap_or_else(|| "subsystem unknown".to_owned());
    let mut dlls: Vec<String> = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("DLL Name:"))
        .map(|d| d.trim().to_owned())
        .collect();
    dlls.sort_by_key(|d| d.to_ascii_lowercase());
    dlls.dedup_by(|a, b| a.eq_ignore_ascii_case(b));
    let foreign: Vec<&String> = dlls
        .iter()
        .filter(|d| d.to_ascii_lowercase().starts_with("lib"))
        .collect();
    if !foreign.is_empty() {
        bail!("{EXE} imports DLLs that Windows does not have: {foreign:?}");
    }
    Ok((subsystem, dlls))
}

/// What one program printed under wine, and its exit code.
struct Ran {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

/// Runs `program args` under wine64 in `prefix`, headless (no `DISPLAY`: only
/// console programs), no stdin, output to files in `scratch`, at most
/// [`WINE_TIMEOUT`].
fn wine(prefix: &Path, scratch: &Path, program: &str, args: &[&str]) -> anyhow::Result<Ran> {
    let out_path = scratch.join("wine-stdout.txt");
    let err_path = scratch.join("wine-stderr.txt");
    let mut child = Command::new(WINE.1)
        .arg(program)
        .args(args)
        .env("WINEPREFIX", prefix)
        .env("WINEARCH", "win64")
        // No debug channels, and no offer to install Mono or Gecko.
        .env("WINEDEBUG", "-all")
        .env("WINEDLLOVERRIDES", "mscoree,mshtml=")
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path)?)
        .stderr(std::fs::File::create(&err_path)?)
        .spawn()
        .with_context(|| format!("starting {} {program}", WINE.1))?;
    let started = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break status;
        }
        if started.elapsed() > WINE_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            bail!(
                "`wine64 {program} {}` did not end in {} s",
                args.join(" "),
                WINE_TIMEOUT.as_secs()
            );
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    let read = |p: &Path| -> anyhow::Result<String> {
        let mut bytes = Vec::new();
        std::fs::File::open(p)?.read_to_end(&mut bytes)?;
        // The console's line ends are CRLF; the checks read lines.
        Ok(String::from_utf8_lossy(&bytes).replace("\r\n", "\n"))
    };
    Ok(Ran {
        code: status.code(),
        stdout: read(&out_path)?,
        stderr: read(&err_path)?,
    })
}

/// Adds [`WINDOWS_TARGET`] through rustup when it is missing.
fn ensure_windows_target() -> anyhow::Result<()> {
    let installed = Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output();
    match installed {
        Ok(out)
            if String::from_utf8_lossy(&out.stdout)
                .lines()
                .any(|l| l.trim() == WINDOWS_TARGET) =>
        {
            Ok(())
        }
        Ok(_) => {
            println!("xtask dist-desktop: rustup target add {WINDOWS_TARGET}");
            cmd(Command::new("rustup").args(["target", "add", WINDOWS_TARGET]))
                .map(|_| ())
                .with_context(|| format!("adding the {WINDOWS_TARGET} target"))
        }
        // Without rustup (a distro toolchain) the build says what is missing.
        Err(_) => {
            println!(
                "xtask dist-desktop: rustup not found; assuming the {WINDOWS_TARGET} target is installed"
            );
            Ok(())
        }
    }
}

/// Installs the Debian package `name` (detected by the file `probe`) with
/// apt-get when it is missing and we are root; else an error naming the command.
fn ensure_package((name, probe): (&str, &str)) -> anyhow::Result<()> {
    if Path::new(probe).exists() {
        return Ok(());
    }
    if !is_root() {
        bail!(
            "missing the system package {name} ({probe}); install it with: \
             sudo apt-get update && sudo apt-get install -y {name}"
        );
    }
    println!("xtask dist-desktop: installing {name} (apt-get)");
    cmd(Command::new("apt-get").arg("update"))?;
    cmd(Command::new("apt-get")
        .args(["install", "-y", "--no-install-recommends", name])
        .env("DEBIAN_FRONTEND", "noninteractive"))?;
    if !Path::new(probe).exists() {
        bail!("installed {name}, but {probe} is still missing");
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const OBJDUMP: &str = "MajorSubsystemVersion\t5\nSubsystem\t\t00000003\t(Windows CUI)\n\
        \tDLL Name: kernel32.dll\n\tDLL Name: USER32.dll\n\tDLL Name: KERNEL32.dll\n\
        \tDLL Name: bcryptprimitives.dll\n";

    #[test]
    fn the_pe_summary_names_the_subsystem_and_each_dll_once() -> anyhow::Result<()> {
        let (subsystem, dlls) = pe_summary(OBJDUMP)?;
        assert_eq!(subsystem, "Windows CUI");
        assert_eq!(dlls, ["bcryptprimitives.dll", "kernel32.dll", "USER32.dll"]);
        Ok(())
    }

    #[test]
    fn a_mingw_runtime_dll_is_an_error_naming_it() {
        let text = format!("{OBJDUMP}\tDLL Name: libwinpthread-1.dll\n");
        let Err(e) = pe_summary(&text) else {
            panic!("libwinpthread-1.dll was accepted");
        };
        assert!(format!("{e}").contains("libwinpthread-1.dll"), "{e}");
    }

    #[test]
    fn the_smoke_profile_is_a_dev_profile_of_its_own() {
        assert!(SMOKE_PROFILE[0].ends_with("inherits=\"dev\""));
        for setting in SMOKE_PROFILE {
            assert!(setting.starts_with("profile.windows-smoke."), "{setting}");
        }
        assert_eq!(WindowsProfile::Smoke.name(), WindowsProfile::Smoke.dir());
    }
}
