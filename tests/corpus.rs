//! The bad-input and fault corpus: every folder under `tests/corpus/` is one case, a careless
//! or hostile input (or a fault such as a killed run or a foreign part) that weatherly once
//! mishandled. `tests/corpus/README.md` describes the `case.toml` format. Each case runs the
//! real binary in a sandbox and checks, besides what the case expects:
//!
//! - no panic (exit code 101, "panicked" on stderr) and no hang (a time limit per step);
//! - every file created or changed lies under the folders the case allows (by default the
//!   case's `out/`), which catches anything written outside `--out`.
//!
//! A failing case names its folder and shows the step's stdout and stderr.

use std::collections::BTreeMap;
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant, SystemTime};

use serde::Deserialize;

/// One case (`case.toml`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    /// What the input is and which defect it guards against.
    about: String,
    /// Folders (relative to the case folder) under which the case may create or change files.
    #[serde(default = "default_writes")]
    writes_only_under: Vec<String>,
    /// The steps, run in order in the case folder.
    steps: Vec<Step>,
}

fn default_writes() -> Vec<String> {
    vec!["out".to_string()]
}

/// One step: run the binary, or change a file between runs.
#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct Step {
    /// Arguments of `weatherly` (placeholders substituted).
    args: Option<Vec<String>>,
    /// Expected exit code (default 0).
    exit: Option<i32>,
    /// Substrings that must all appear on stderr.
    #[serde(default)]
    stderr: Vec<String>,
    /// Substrings that must not appear on stderr.
    #[serde(default)]
    stderr_not: Vec<String>,
    /// Substrings that must all appear on stdout.
    #[serde(default)]
    stdout: Vec<String>,
    /// Substrings that must not appear on stdout.
    #[serde(default)]
    stdout_not: Vec<String>,
    /// Environment variables for the run.
    #[serde(default)]
    env: BTreeMap<String, String>,
    /// Time limit of the run [s] (default 300).
    timeout_s: Option<u64>,
    /// Copy a file or folder of the case folder: `[from, to]`.
    copy: Option<[String; 2]>,
    /// Write a file of the case folder: `[path, text]` (placeholders substituted).
    write: Option<[String; 2]>,
    /// Remove a file or folder of the case folder.
    remove: Option<String>,
    /// Files (relative to the case folder) that must exist after this step.
    #[serde(default)]
    exists: Vec<String>,
    /// Files (relative to the case folder) that must not exist after this step.
    #[serde(default)]
    absent: Vec<String>,
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `@REPO@` is the repository, `@SANDBOX@` the sandbox root (three folders above the case
/// folder, so that `../../../x` and `@SANDBOX@/x` both land inside it), `@CASE@` the case
/// folder.
fn substitute(text: &str, sandbox: &Path, case: &Path) -> String {
    text.replace("@REPO@", &repo().display().to_string())
        .replace("@SANDBOX@", &sandbox.display().to_string())
        .replace("@CASE@", &case.display().to_string())
}

fn copy_tree(from: &Path, to: &Path, sandbox: &Path, case: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target, sandbox, case);
        } else {
            let bytes = std::fs::read(entry.path()).unwrap();
            match String::from_utf8(bytes) {
                Ok(text) => std::fs::write(&target, substitute(&text, sandbox, case)).unwrap(),
                Err(e) => std::fs::write(&target, e.into_bytes()).unwrap(),
            }
        }
    }
}

/// Every file under `root` with its modification time and length.
fn snapshot(root: &Path) -> BTreeMap<PathBuf, (SystemTime, u64)> {
    let mut files = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(dir) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&dir) else {
            continue;
        };
        for entry in entries.flatten() {
            let Ok(meta) = entry.path().symlink_metadata() else {
                continue;
            };
            if meta.is_dir() {
                stack.push(entry.path());
            } else {
                files.insert(
                    entry.path(),
                    (
                        meta.modified().unwrap_or(SystemTime::UNIX_EPOCH),
                        meta.len(),
                    ),
                );
            }
        }
    }
    files
}

fn run_step(name: &str, i: usize, step: &Step, sandbox: &Path, case: &Path) -> Result<(), String> {
    let here = |p: &str| case.join(substitute(p, sandbox, case));
    if let Some([from, to]) = &step.copy {
        let (from, to) = (here(from), here(to));
        if from.is_dir() {
            copy_tree(&from, &to, sandbox, case);
        } else {
            std::fs::copy(&from, &to).map_err(|e| format!("copy {from:?}: {e}"))?;
        }
    }
    if let Some([path, text]) = &step.write {
        std::fs::write(here(path), substitute(text, sandbox, case)).map_err(|e| e.to_string())?;
    }
    if let Some(path) = &step.remove {
        let path = here(path);
        let _ = std::fs::remove_dir_all(&path);
        let _ = std::fs::remove_file(&path);
    }
    if let Some(args) = &step.args {
        let args: Vec<String> = args.iter().map(|a| substitute(a, sandbox, case)).collect();
        let mut child = Command::new(env!("CARGO_BIN_EXE_weatherly"))
            .args(&args)
            .current_dir(case)
            .envs(&step.env)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| e.to_string())?;
        // Read both pipes beside the wait, so that a chatty process cannot fill a pipe.
        let mut out_pipe = child.stdout.take().unwrap();
        let mut err_pipe = child.stderr.take().unwrap();
        let out_reader = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = out_pipe.read_to_string(&mut s);
            s
        });
        let err_reader = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = err_pipe.read_to_string(&mut s);
            s
        });
        let limit = Duration::from_secs(step.timeout_s.unwrap_or(300));
        let start = Instant::now();
        let status = loop {
            if let Some(status) = child.try_wait().map_err(|e| e.to_string())? {
                break Some(status);
            }
            if start.elapsed() > limit {
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let stdout = out_reader.join().unwrap_or_default();
        let stderr = err_reader.join().unwrap_or_default();
        let shown = || {
            format!(
                "case {name}, step {i}: weatherly {}\n--- stdout\n{stdout}\n--- stderr\n{stderr}",
                args.join(" ")
            )
        };
        let Some(status) = status else {
            return Err(format!("hung (killed after {limit:?})\n{}", shown()));
        };
        let code = status.code();
        if code == Some(101) || stderr.contains("panicked") {
            return Err(format!("panicked\n{}", shown()));
        }
        let expected = step.exit.unwrap_or(0);
        if code != Some(expected) {
            return Err(format!("exit {code:?}, expected {expected}\n{}", shown()));
        }
        for s in &step.stderr {
            if !stderr.contains(&substitute(s, sandbox, case)) {
                return Err(format!("stderr lacks {s:?}\n{}", shown()));
            }
        }
        for s in &step.stderr_not {
            if stderr.contains(&substitute(s, sandbox, case)) {
                return Err(format!("stderr has {s:?}\n{}", shown()));
            }
        }
        for s in &step.stdout {
            if !stdout.contains(&substitute(s, sandbox, case)) {
                return Err(format!("stdout lacks {s:?}\n{}", shown()));
            }
        }
        for s in &step.stdout_not {
            if stdout.contains(&substitute(s, sandbox, case)) {
                return Err(format!("stdout has {s:?}\n{}", shown()));
            }
        }
    }
    for f in &step.exists {
        if !here(f).exists() {
            return Err(format!("case {name}, step {i}: {f} does not exist"));
        }
    }
    for f in &step.absent {
        if here(f).exists() {
            return Err(format!("case {name}, step {i}: {f} exists"));
        }
    }
    Ok(())
}

fn run_case(dir: &Path, root: &Path) -> Result<(), String> {
    let name = dir.file_name().unwrap().to_string_lossy().to_string();
    let text =
        std::fs::read_to_string(dir.join("case.toml")).map_err(|e| format!("{name}: {e}"))?;
    let case: Case = toml::from_str(&text).map_err(|e| format!("{name}/case.toml: {e}"))?;
    assert!(
        !case.about.trim().is_empty(),
        "{name}: say what the case is"
    );
    let sandbox = root.join(&name);
    let _ = std::fs::remove_dir_all(&sandbox);
    let case_dir = sandbox.join("a").join("b").join("c").join("case");
    copy_tree(dir, &case_dir, &sandbox, &case_dir);
    let before = snapshot(&sandbox);
    for (i, step) in case.steps.iter().enumerate() {
        run_step(&name, i, step, &sandbox, &case_dir)?;
        let allowed: Vec<PathBuf> = case
            .writes_only_under
            .iter()
            .map(|p| case_dir.join(p))
            .collect();
        for (path, stamp) in snapshot(&sandbox) {
            let changed = before.get(&path) != Some(&stamp);
            let step_wrote_it = [
                &step.copy.as_ref().map(|c| c[1].clone()),
                &step.write.as_ref().map(|w| w[0].clone()),
            ]
            .into_iter()
            .flatten()
            .any(|p| path.starts_with(case_dir.join(p)));
            if changed && !step_wrote_it && !allowed.iter().any(|a| path.starts_with(a)) {
                return Err(format!(
                    "case {name}, step {i}: wrote {} outside {:?}",
                    path.display(),
                    case.writes_only_under
                ));
            }
        }
    }
    Ok(())
}

#[test]
fn every_corpus_case_behaves() {
    let corpus = repo().join("tests/corpus");
    let root = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("corpus");
    let mut cases: Vec<PathBuf> = std::fs::read_dir(&corpus)
        .unwrap()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("case.toml").exists())
        .collect();
    cases.sort();
    assert!(!cases.is_empty(), "no cases in {}", corpus.display());
    // WEATHERLY_CORPUS_CASE=<folder> runs one case.
    if let Ok(only) = std::env::var("WEATHERLY_CORPUS_CASE") {
        cases.retain(|c| c.file_name().is_some_and(|n| n.to_string_lossy() == only));
    }
    // Cases are independent: run them two at a time.
    let failures: Vec<String> = std::thread::scope(|s| {
        let chunks: Vec<&[PathBuf]> = cases.chunks(cases.len().div_ceil(2).max(1)).collect();
        let handles: Vec<_> = chunks
            .into_iter()
            .map(|chunk| {
                let root = &root;
                s.spawn(move || {
                    chunk
                        .iter()
                        .filter_map(|c| run_case(c, root).err())
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().unwrap())
            .collect()
    });
    assert!(
        failures.is_empty(),
        "{} of {} corpus cases failed:\n\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n\n")
    );
}
