//! Ctrl-C (SIGINT) in a long grid or sweep: the rows that finished are
//! printed (with `--json`, as valid JSON with `"interrupted": true`), a line
//! on stderr says how far it got, and the exit code is 130. A closer's grid
//! streams its rows as they finish, as a free door's does.

use std::io::Read;
use std::os::unix::process::CommandExt;
use std::process::{Child, Command, Stdio};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use serde_json::Value;

use crate::support::params_path;

/// `door-opt args` with SIGINT at its default action (a test runner
/// started in the background may have it ignored, which a child inherits).
fn spawn(args: &[&str]) -> Child {
    let mut c = Command::new(env!("CARGO_BIN_EXE_door-opt"));
    c.args(args).stdout(Stdio::piped()).stderr(Stdio::piped());
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        c.pre_exec(|| {
            libc::signal(libc::SIGINT, libc::SIG_DFL);
            Ok(())
        });
    }
    c.spawn().expect("run door-opt")
}

fn interrupt(child: &Child) {
    // SAFETY: a signal to our own child, which has not been waited for.
    assert_eq!(unsafe { libc::kill(child.id() as i32, libc::SIGINT) }, 0);
}

/// The child's stdout, chunk by chunk, from a thread.
fn chunks(child: &mut Child) -> mpsc::Receiver<Vec<u8>> {
    let mut out = child.stdout.take().unwrap();
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let mut buf = [0u8; 1 << 16];
        while let Ok(n) = out.read(&mut buf) {
            if n == 0 || tx.send(buf[..n].to_vec()).is_err() {
                break;
            }
        }
    });
    rx
}

/// Waits for the child, killing it after `limit`; (exit code, stderr).
fn finish(mut child: Child, limit: Duration) -> (Option<i32>, String) {
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            child
                .stderr
                .take()
                .unwrap()
                .read_to_string(&mut err)
                .unwrap();
            return (status.code(), err);
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            panic!("door-opt did not stop within {limit:?} of SIGINT");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Rows solved ahead of the one printed next (src/search/grid.rs): the
/// first output of a grid that printed only whole chunks of rows would come
/// with at least this many rows done.
fn chunk_rows() -> usize {
    4 * std::thread::available_parallelism().map_or(1, |n| n.get())
}

#[test]
fn ctrl_c_on_a_closer_grid_prints_the_rows_that_finished_as_json_and_exits_130() {
    let closer = params_path("door-closer.toml");
    // 301 x 301 closer bases with 8 starts each: many minutes; each row a
    // few seconds.
    let mut child = spawn(&[
        "--params",
        closer.to_str().unwrap(),
        "grid",
        "--x=-0.6:0",
        "--y=-0.6:0",
        "--step",
        "0.002",
        "--json",
        "--yes",
    ]);
    let rx = chunks(&mut child);
    // The first row's points, as soon as it has finished.
    let mut out = rx
        .recv_timeout(Duration::from_secs(120))
        .expect("no row printed within 120 s: rows must stream as they finish");
    interrupt(&child);
    let (code, err) = finish(child, Duration::from_secs(60));
    out.extend(rx.iter().flatten());
    assert_eq!(code, Some(130), "stderr: {err}");
    let v: Value = serde_json::from_slice(&out).unwrap_or_else(|e| {
        panic!(
            "stdout is not one JSON object ({e}): …{}",
            String::from_utf8_lossy(&out[out.len().saturating_sub(300)..])
        )
    });
    assert_eq!(v["interrupted"], Value::Bool(true), "{err}");
    let rows = v["rows_finished"].as_u64().unwrap() as usize;
    let points = v["points"].as_array().unwrap();
    assert_eq!(points.len(), rows * 301, "whole rows only");
    assert!(rows >= 1, "the printed row is in the JSON");
    assert!(
        rows < chunk_rows(),
        "the first output came with {rows} rows done: not streamed row by row"
    );
    let counted: u64 = v["counts"]
        .as_object()
        .unwrap()
        .values()
        .map(|n| n.as_u64().unwrap())
        .sum();
    assert_eq!(
        counted as usize,
        points.len(),
        "the counts are the printed points'"
    );
    assert!(v["refined"].is_null());
    assert!(
        err.contains("interrupted") && err.contains(&format!("{rows} of 301 rows")),
        "{err}"
    );
}

#[test]
fn ctrl_c_on_a_text_grid_reports_the_finished_points_and_exits_130() {
    let mut child = spawn(&["grid", "--x=-1:0", "--y=-1:0", "--step", "0.001", "--yes"]);
    let rx = chunks(&mut child);
    std::thread::sleep(Duration::from_secs(2));
    interrupt(&child);
    let (code, err) = finish(child, Duration::from_secs(60));
    let out = String::from_utf8(rx.iter().flatten().collect()).unwrap();
    assert_eq!(code, Some(130), "stderr: {err}");
    assert!(out.contains("of 1002001 points, interrupted"), "{out}");
    assert!(
        err.contains("interrupted (Ctrl-C)") && err.contains("of 1001 rows"),
        "{err}"
    );
}

#[test]
fn ctrl_c_on_a_sweep_prints_the_scenarios_that_finished_and_exits_130() {
    let mut child = spawn(&[
        "grid",
        "--x=-1:0",
        "--y=-1:0",
        "--step",
        "0.01",
        "--vary",
        "door.mass=5,15,32.1,45",
        "--vary",
        "door.closer.preload=0,5,10",
        "--robust",
        "regret",
        "--json",
        "--yes",
    ]);
    let rx = chunks(&mut child);
    std::thread::sleep(Duration::from_secs(3));
    interrupt(&child);
    let (code, err) = finish(child, Duration::from_secs(60));
    let out: Vec<u8> = rx.iter().flatten().collect();
    assert_eq!(code, Some(130), "stderr: {err}");
    let v: Value = serde_json::from_slice(&out).expect("stdout is one JSON object");
    assert_eq!(v["interrupted"], Value::Bool(true));
    let done = v["scenarios"].as_array().unwrap().len();
    assert_eq!(v["scenarios_finished"].as_u64(), Some(done as u64));
    assert!(done < 12, "the sweep finished before the interrupt");
    assert!(v["robust"].is_null(), "no robust base from some scenarios");
    assert!(err.contains(&format!("{done} of 12 scenarios")), "{err}");
}
