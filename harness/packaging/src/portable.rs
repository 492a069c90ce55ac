//! FMU binaries that load on the Linux systems engineering teams run, not only on ones as new as
//! the build machine.
//!
//! The floor is manylinux2014 (PEP 599): symbol versions of glibc 2.17 and of GCC 4.8's
//! libgcc_s at most, and no shared library beyond glibc's own and libgcc_s. `build` gets there
//! with cargo-zigbuild, which links the unchanged cdylibs against glibc 2.17's symbol versions;
//! `Needs` reads what a binary actually asks of its host, from its ELF dynamic section and
//! version-needs table, so nothing is assumed about how it was built.

use crate::error::{Error, Result, io};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The name the floor goes by, as stated in the model descriptions.
pub const FLOOR: &str = "manylinux2014";

/// Where binaries on the floor load, as the descriptions, the documentation and `package` say it.
pub const LOADS_ON: &str = "x86-64 Linux with glibc 2.17 or newer: RHEL and CentOS 7 or later, Debian 8 or \
                            later, Ubuntu 14.04 or later, SLES 12 or later";

/// The highest version of each versioned library the floor allows.
const FLOOR_VERSIONS: [(&str, &[u32]); 2] = [("GLIBC", &[2, 17]), ("GCC", &[4, 8, 0])];

/// Libraries the floor allows: glibc (which until 2.34 kept threads, `dlopen` and real-time
/// clocks in libraries of their own), libgcc_s and the dynamic loader.
const FLOOR_LIBRARIES: [&str; 7] =
    ["libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2", "librt.so.1", "libgcc_s.so.1", "ld-linux-x86-64.so.2"];

/// The target cargo-zigbuild links for: the host's triple, with glibc 2.17's symbol versions
/// (the suffix, which cargo-zigbuild leaves out of the output directory's name).
const TRIPLE: &str = "x86_64-unknown-linux-gnu";
const GLIBC_SUFFIX: &str = ".2.17";

/// The build tools, pinned, from PyPI: zig as the linker and cargo's subcommand that drives it.
const TOOLS: [&str; 2] = ["ziglang==0.17.1", "cargo-zigbuild==0.24.1"];

/// What a shared library asks of the system that loads it.
#[derive(Debug, Clone, PartialEq)]
pub struct Needs {
    /// The highest version needed of each versioned library, by prefix ("GLIBC" -> [2, 14]).
    pub highest: BTreeMap<String, Vec<u32>>,
    /// Needed versions without a number (`GLIBC_PRIVATE`), which no other glibc promises.
    pub unnumbered: Vec<String>,
    /// The shared libraries it links (DT_NEEDED).
    pub libraries: Vec<String>,
}

impl Needs {
    /// Reads an ELF shared object; anything that is not one is an error.
    pub fn read(elf: &[u8]) -> Result<Needs, &'static str> {
        let elf = goblin::elf::Elf::parse(elf).map_err(|_| "not an ELF shared library")?;
        let mut highest: BTreeMap<String, Vec<u32>> = BTreeMap::new();
        let mut unnumbered = Vec::new();
        for need in elf.verneed.iter().flat_map(|section| section.iter()) {
            for aux in need.iter() {
                let name = elf.dynstrtab.get_at(aux.vna_name).ok_or("symbol version name outside the string table")?;
                match split_version(name) {
                    Some((prefix, number)) => {
                        let entry = highest.entry(prefix.to_owned()).or_default();
                        if number > *entry {
                            *entry = number;
                        }
                    }
                    None => unnumbered.push(name.to_owned()),
                }
            }
        }
        unnumbered.sort();
        unnumbered.dedup();
        Ok(Needs { highest, unnumbered, libraries: elf.libraries.iter().map(|l| l.to_string()).collect() })
    }

    /// The glibc the binary needs at least, as "2.14".
    pub fn glibc(&self) -> Option<String> {
        self.highest.get("GLIBC").map(|v| dotted(v))
    }

    /// Everything that breaks the floor, one phrase each; empty when the binary is within it.
    pub fn beyond_floor(&self) -> Vec<String> {
        let mut beyond = Vec::new();
        for (prefix, version) in &self.highest {
            match FLOOR_VERSIONS.iter().find(|(p, _)| p == prefix) {
                Some((_, max)) if version.as_slice() <= *max => {}
                Some((_, max)) => beyond.push(format!("{prefix}_{} (floor {prefix}_{})", dotted(version), dotted(max))),
                None => beyond.push(format!("{prefix}_{} (a versioned library outside the floor)", dotted(version))),
            }
        }
        beyond.extend(self.unnumbered.iter().map(|v| format!("{v} (an unnumbered version)")));
        beyond.extend(
            self.libraries
                .iter()
                .filter(|l| !FLOOR_LIBRARIES.contains(&l.as_str()))
                .map(|l| format!("{l} (not a glibc or libgcc_s library)")),
        );
        beyond
    }

    /// One line for a person: the versions and libraries needed.
    pub fn summary(&self) -> String {
        let versions: Vec<String> = self.highest.iter().map(|(p, v)| format!("{p}_{}", dotted(v))).collect();
        format!("needs {} and {}", versions.join(", "), self.libraries.join(" "))
    }
}

/// `GLIBC_2.17` -> ("GLIBC", [2, 17]); `None` for a name without a version number.
fn split_version(name: &str) -> Option<(&str, Vec<u32>)> {
    let (prefix, number) = name.rsplit_once('_')?;
    let number: Option<Vec<u32>> = number.split('.').map(|n| n.parse().ok()).collect();
    Some((prefix, number?))
}

fn dotted(version: &[u32]) -> String {
    version.iter().map(u32::to_string).collect::<Vec<_>>().join(".")
}

/// The `<Platform>` element every model description carries in its VendorAnnotations: the floor
/// the binaries are built for, or (with `measured`) what binaries that missed it need instead.
pub fn platform_element(binaries: &str, measured: Option<&Needs>) -> String {
    match measured {
        None => format!(
            "<Platform binaries=\"{binaries}\" floor=\"{FLOOR}\" glibc=\"2.17\" description=\"loads on {LOADS_ON}\"/>"
        ),
        Some(needs) => format!(
            "<Platform binaries=\"{binaries}\" floor=\"none\" glibc=\"{}\" description=\"native build, not portable: loads only where glibc is {} or newer\"/>",
            needs.glibc().unwrap_or_default(),
            needs.glibc().unwrap_or_default()
        ),
    }
}

/// Builds the four model cdylibs and the container's for the floor in `<workspace>/target/portable` and returns the
/// directory holding them. The tools go to `<workspace>/target/portable-tools`, installed once.
pub fn build(workspace: &Path) -> Result<PathBuf> {
    if !(workspace.join("Cargo.toml").is_file() && workspace.join("modeldescriptions").is_dir()) {
        return Err(Error::Missing(format!(
            "{} is not the lisa-acq workspace this executable was built in",
            workspace.display()
        )));
    }
    let target = workspace.join("target");
    let tools = install_tools(&target.join("portable-tools"))?;
    let path = std::env::join_paths(
        std::iter::once(tools.join("bin")).chain(std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())),
    )
    .map_err(|_| Error::Tool(format!("{} cannot be put on PATH", tools.display())))?;
    let mut cargo =
        cargo(workspace, &["zigbuild", "--release", "--locked", "--target", &format!("{TRIPLE}{GLIBC_SUFFIX}")]);
    cargo.env("PATH", path).arg("--target-dir").arg(target.join("portable"));
    run(&mut cargo)?;
    Ok(built_dir(workspace))
}

/// Where [`build`] leaves the libraries of `workspace`.
pub fn built_dir(workspace: &Path) -> PathBuf {
    workspace.join("target").join("portable").join(TRIPLE).join("release")
}

/// `cargo args`, in the workspace, for the model packages. Run under cargo (`cargo run`, a test
/// of this crate), it would inherit variables cargo reads itself: the target's flags, which would
/// override the ones cargo-zigbuild sets, and the wrapper `cargo clippy` runs rustc through;
/// neither is meant for these libraries.
fn cargo(workspace: &Path, args: &[&str]) -> Command {
    let mut cargo = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    cargo.current_dir(workspace).env_remove("CARGO_ENCODED_RUSTFLAGS").env_remove("RUSTC_WORKSPACE_WRAPPER").args(args);
    for library in crate::MODELS.iter().map(|m| m.library).chain([crate::container::LIBRARY]) {
        cargo.args(["-p", &package_of(library)]);
    }
    cargo
}

/// The cargo package that builds `lib<snake_case>.so`.
fn package_of(library: &str) -> String {
    library.trim_start_matches("lib").trim_end_matches(".so").replace('_', "-")
}

/// A Python environment holding `TOOLS`; reused while its record of what it holds matches.
fn install_tools(venv: &Path) -> Result<PathBuf> {
    let record = venv.join("lisa-acq-tools.txt");
    let wanted = TOOLS.join("\n");
    if std::fs::read_to_string(&record).is_ok_and(|r| r == wanted) && venv.join("bin/cargo-zigbuild").is_file() {
        return Ok(venv.to_path_buf());
    }
    eprintln!("installing {} from PyPI into {}", TOOLS.join(" "), venv.display());
    if venv.exists() {
        std::fs::remove_dir_all(venv).map_err(io(format!("cannot remove {}", venv.display())))?;
    }
    run(Command::new("python3").args(["-m", "venv"]).arg(venv))?;
    run(Command::new(venv.join("bin/python"))
        .args(["-m", "pip", "install", "--quiet", "--disable-pip-version-check", "--timeout", "30", "--retries", "2"])
        .args(TOOLS))?;
    std::fs::write(&record, wanted).map_err(io(format!("cannot write {}", record.display())))?;
    Ok(venv.to_path_buf())
}

fn run(command: &mut Command) -> Result<()> {
    let shown = format!("{command:?}");
    let status = command.status().map_err(|e| Error::Tool(format!("cannot start {shown}: {e}")))?;
    if !status.success() {
        return Err(Error::Tool(format!("{shown} failed ({status})")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn needs(versions: &[&str], libraries: &[&str]) -> Needs {
        let mut highest: BTreeMap<String, Vec<u32>> = BTreeMap::new();
        for v in versions {
            let (p, n) = split_version(v).unwrap();
            let e = highest.entry(p.to_owned()).or_default();
            *e = (*e).clone().max(n);
        }
        Needs { highest, unnumbered: vec![], libraries: libraries.iter().map(|l| l.to_string()).collect() }
    }

    #[test]
    fn versions_compare_as_numbers() {
        assert!(
            needs(&["GLIBC_2.9", "GLIBC_2.17", "GCC_4.2.0"], &["libc.so.6", "libgcc_s.so.1"]).beyond_floor().is_empty()
        );
        let beyond = needs(&["GLIBC_2.2.5", "GLIBC_2.18"], &["libc.so.6"]).beyond_floor();
        assert_eq!(beyond, ["GLIBC_2.18 (floor GLIBC_2.17)"]);
        assert_eq!(needs(&["GLIBC_2.34"], &[]).glibc().as_deref(), Some("2.34"));
    }

    #[test]
    fn foreign_libraries_and_unnumbered_versions_break_the_floor() {
        let mut n = needs(&["GLIBCXX_3.4"], &["libstdc++.so.6"]);
        n.unnumbered.push("GLIBC_PRIVATE".into());
        assert_eq!(n.beyond_floor().len(), 3, "{:?}", n.beyond_floor());
    }

    #[test]
    fn this_executable_is_read() {
        // The test binary is an ELF linked against the host's glibc.
        let exe = std::fs::read(std::env::current_exe().unwrap()).unwrap();
        let n = Needs::read(&exe).unwrap();
        assert!(n.glibc().is_some() && n.libraries.iter().any(|l| l == "libc.so.6"), "{n:?}");
        assert!(Needs::read(b"\x7fELF but truncated").is_err());
    }

    #[test]
    fn every_model_description_states_the_floor_once() {
        for m in crate::MODELS {
            assert_eq!(
                m.model_description.matches(&platform_element("linux64", None)).count(),
                1,
                "{}",
                m.model_identifier
            );
        }
    }

    #[test]
    fn packages_follow_the_crate_names() {
        assert_eq!(package_of("libfar_field_link.so"), "far-field-link");
    }
}
