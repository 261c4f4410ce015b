//! `weatherly study slurm` end to end on a real Slurm cluster: the job array's shards and the
//! dependent merge job must give exactly the parts and the verdict of a single-process run.
//!
//! Needs a running cluster (`.ci/slurm-up.sh` starts a single-node one on localhost), so it is
//! `#[ignore]`d: plain `cargo test` counts it as ignored in its summary, and `.ci/run` runs it
//! with `cargo test -- --ignored` after starting the cluster, where a missing or broken
//! cluster fails it.

mod common;

use std::process::{Command, Output};
use std::time::{Duration, Instant};

use common::{study_parts, study_verdict, tiny_study};

fn weatherly(args: &[&str]) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_weatherly"))
        .args(args)
        .output()
        .expect("run weatherly");
    assert!(
        out.status.success(),
        "weatherly {args:?}: {}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

fn cluster_ready() -> Result<(), String> {
    let out = Command::new("sinfo")
        .args(["-h", "-o", "%T"])
        .output()
        .map_err(|e| format!("sinfo: {e}"))?;
    let states = String::from_utf8_lossy(&out.stdout).to_string();
    if out.status.success()
        && states
            .lines()
            .any(|s| matches!(s.trim(), "idle" | "mixed" | "allocated"))
    {
        Ok(())
    } else {
        Err(format!(
            "no usable Slurm node (sinfo: {states:?}, {})",
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

#[test]
#[ignore = "needs a Slurm cluster (.ci/slurm-up.sh)"]
fn job_array_and_merge_equal_a_single_process_run() {
    if let Err(why) = cluster_ready() {
        panic!("{why} (start one with .ci/slurm-up.sh)");
    }
    let dir = std::env::temp_dir().join(format!("weatherly-slurm-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let study = tiny_study(&dir, 6);
    let s = study.to_str().unwrap();
    let single = dir.join("single");
    let sharded = dir.join("sharded");
    weatherly(&[
        "study",
        "run",
        s,
        "--out",
        single.to_str().unwrap(),
        "--quiet",
    ]);

    let out = weatherly(&[
        "study",
        "slurm",
        s,
        "--shards",
        "3",
        "--threads",
        "1",
        "--time",
        "00:20:00",
        "--out",
        sharded.to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&out.stdout).contains("3 array tasks"));
    let script = sharded.join("slurm/study.sbatch");
    assert!(
        std::fs::read_to_string(&script)
            .unwrap()
            .contains("#SBATCH --array=0-2")
    );

    let submit = Command::new("timeout")
        .arg("900")
        .arg(sharded.join("slurm/submit.sh"))
        .arg("--wait")
        .current_dir(&dir)
        .output()
        .unwrap();
    let logs = || {
        std::fs::read_dir(sharded.join("slurm"))
            .map(|d| {
                d.flatten()
                    .filter(|e| e.file_name().to_string_lossy().ends_with(".out"))
                    .map(|e| {
                        format!(
                            "== {:?}\n{}",
                            e.file_name(),
                            std::fs::read_to_string(e.path()).unwrap_or_default()
                        )
                    })
                    .collect::<Vec<_>>()
                    .join("\n")
            })
            .unwrap_or_default()
    };
    assert!(
        submit.status.success(),
        "submit: {}\n{}\n{}",
        String::from_utf8_lossy(&submit.stdout),
        String::from_utf8_lossy(&submit.stderr),
        logs()
    );
    // `sbatch --wait` returns when the merge job ends; the verdict is its last write.
    let start = Instant::now();
    while !sharded.join("verdict.json").exists() && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(200));
    }
    assert!(
        sharded.join("verdict.json").exists(),
        "no verdict after the merge job:\n{}",
        logs()
    );
    let task_logs = logs();
    for k in 0..3 {
        assert!(
            task_logs.contains(&format!("shard {k}/3")),
            "task {k} ran as shard {k}/3:\n{task_logs}"
        );
    }
    assert!(
        study_parts(&single) == study_parts(&sharded),
        "the shards' parts equal the single run's"
    );
    assert_eq!(study_verdict(&single), study_verdict(&sharded));
}
