//! `cargo xtask dist-desktop`: the release binary an instructor can copy to
//! another Linux machine.
//!
//! Builds `mat4lab-desktop` with the release profile (fat LTO, one codegen unit),
//! strips it, and copies it to `dist-desktop/` with a README, the licenses and
//! the third-party notices (which the Settings menu names). The binary links
//! only libc, libm and libgcc_s; Vulkan, X11 and Wayland are opened at run time,
//! so any desktop Linux with a GPU driver (or Mesa's lavapipe) runs it.

use std::process::{Command, ExitCode};

use anyhow::{Context as _, bail};

use crate::process::{cargo, target_dir, workspace_root};

/// Builds, strips and copies the desktop binary into `dist-desktop/`.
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
    Ok(ExitCode::SUCCESS)
}
