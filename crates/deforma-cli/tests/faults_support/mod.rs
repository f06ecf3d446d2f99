//! What the fault-injection tests (`tests/faults_*.rs`) share: every output kind with a short
//! and a long run of it, a snapshot of a folder to compare, the temporary files left beside it,
//! signals sent to a child, and a size-limited tmpfs.

// Each test file is its own crate and uses only part of this.
#![allow(dead_code)]

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// How long a run is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Len {
    Short,
    Medium,
    Long,
}

/// An output kind of `deforma run --out` (or `study --out`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Series,
    Obj,
    Png,
    Gif,
    Mp4,
    Gltf,
    Study,
}

pub const KINDS: [Kind; 7] = [
    Kind::Series,
    Kind::Obj,
    Kind::Png,
    Kind::Gif,
    Kind::Mp4,
    Kind::Gltf,
    Kind::Study,
];

impl Kind {
    /// The arguments of a run of this kind into `out`, of a length: `Short` takes a fraction of
    /// a second, `Medium` a few seconds and writes a few MB, `Long` runs for minutes (it is to
    /// be stopped). `variant` changes what it writes (another ball mass), so two runs of one
    /// length write different files.
    pub fn args(self, out: &Path, len: Len, variant: u32) -> Vec<String> {
        let steps = match len {
            Len::Short => "200",
            Len::Medium => "5000",
            Len::Long => "5000000",
        };
        let mut a: Vec<String> = match self {
            Kind::Study => {
                let duration = if len == Len::Long { "1000" } else { "0.05" };
                vec![
                    "study",
                    "ball-speed",
                    "--values",
                    "300,600,900",
                    "--duration",
                    duration,
                ]
            }
            _ => vec!["run", "goal", "--steps", steps],
        }
        .into_iter()
        .map(String::from)
        .collect();
        let more: &[&str] = match self {
            Kind::Series => &["--fps", "1000"],
            Kind::Obj => &["--frames", "obj", "--fps", "100"],
            Kind::Png => &["--render", "png", "--size", "64x36", "--fps", "100"],
            Kind::Gif => &["--render", "gif", "--size", "160x90", "--fps", "100"],
            Kind::Mp4 => &["--render", "mp4", "--size", "160x90", "--fps", "100"],
            // A long run at 100 frames/s would pass glTF's 4 GiB, which is refused before it runs.
            // Lines, the smaller net (a few MB in `Medium`, which the full-disk test's tmpfs
            // must hold twice over); the tubes' file is the same transaction, three times larger.
            Kind::Gltf if len == Len::Long => {
                &["--export", "gltf", "--gltf-net", "lines", "--fps", "2"]
            }
            Kind::Gltf => &["--export", "gltf", "--gltf-net", "lines", "--fps", "100"],
            Kind::Study => &[],
        };
        a.extend(more.iter().map(|s| s.to_string()));
        a.push("--set".into());
        a.push(format!("ball.mass={}", 3 + variant));
        a.push("--out".into());
        a.push(out.display().to_string());
        a
    }

    /// Whether the kind needs ffmpeg.
    pub fn needs_ffmpeg(self) -> bool {
        self == Kind::Mp4
    }
}

/// Whether a program runs (`PROGRAM -version`).
pub fn have(program: &str) -> bool {
    Command::new(program)
        .arg("-version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .map(|s| s.success())
        .unwrap_or(false)
}

/// Whether CI asks every test to run (a missing tool then fails the test instead of skipping it).
pub fn in_ci() -> bool {
    std::env::var("CI").map(|v| v == "true").unwrap_or(false)
}

/// Whether a test needing `what` may go on: yes if present; if not, fails under CI and says
/// why it skips otherwise.
pub fn need(present: bool, what: &str) -> bool {
    if present {
        return true;
    }
    assert!(
        !in_ci(),
        "this test needs {what}, which CI installs (.ci/run); it is missing"
    );
    eprintln!("SKIPPED: {what} is missing (CI=true makes this a failure)");
    false
}

/// A fresh, empty folder for one test.
pub fn fresh(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("deforma-faults-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

/// Every file and folder under `dir`, by path, with a folder's mark or a file's bytes' hash
/// and length: equal snapshots mean the same files with the same bytes.
pub fn snapshot(dir: &Path) -> BTreeMap<String, (u64, u64)> {
    use std::hash::{Hash, Hasher};
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let p = e.path();
            let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
            if p.is_dir() {
                out.insert(format!("{rel}/"), (0, 0));
                stack.push(p);
            } else {
                let bytes = std::fs::read(&p).unwrap_or_default();
                let mut h = std::collections::hash_map::DefaultHasher::new();
                bytes.hash(&mut h);
                out.insert(rel, (h.finish(), bytes.len() as u64));
            }
        }
    }
    out
}

/// The temporary files and folders under `dir` (deforma's `.deforma-tmp-*`, and any `*.tmp`).
pub fn temporaries(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with(".deforma-tmp-") || name.ends_with(".tmp") {
                found.push(e.path().display().to_string());
            } else if e.path().is_dir() {
                stack.push(e.path());
            }
        }
    }
    found
}

/// Runs deforma with `args` to its end: (exit code, stderr).
pub fn run(args: &[String]) -> (Option<i32>, String) {
    run_env(args, &[])
}

/// Runs deforma with `args` and environment variables `env` to its end: (exit code, stderr).
pub fn run_env(args: &[String], env: &[(&str, &Path)]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_deforma"))
        .args(args)
        .envs(env.iter().map(|(k, v)| (k, v)))
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .output()
        .expect("deforma runs");
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs deforma with `args` and asserts it succeeds.
pub fn run_ok(args: &[String]) {
    let (code, err) = run(args);
    assert_eq!(code, Some(0), "deforma {}: {err}", args.join(" "));
}

/// Starts deforma with `args` in the background (stderr piped).
pub fn start(args: &[String]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_deforma"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("deforma starts")
}

/// Waits until a deforma temporary folder in `parent` holds at least `bytes` bytes of output
/// (the run is under way), or panics after a minute.
pub fn wait_for_staging(parent: &Path, bytes: u64, child: &mut Child) -> PathBuf {
    let t0 = Instant::now();
    loop {
        if let Ok(Some(status)) = child.try_wait() {
            panic!("deforma ended ({status}) before it was stopped");
        }
        if let Ok(entries) = std::fs::read_dir(parent) {
            for e in entries.flatten() {
                if e.file_name().to_string_lossy().starts_with(".deforma-tmp-") {
                    let size: u64 = snapshot(&e.path()).values().map(|v| v.1).sum();
                    if size >= bytes {
                        return e.path();
                    }
                }
            }
        }
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "no output staged in {}",
            parent.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Sends a signal (`INT`, `KILL`, ...) to a child.
pub fn signal(child: &Child, sig: &str) {
    let ok = Command::new("kill")
        .arg(format!("-{sig}"))
        .arg(child.id().to_string())
        .status()
        .map(|s| s.success())
        .unwrap_or(false);
    assert!(ok, "kill -{sig} {}", child.id());
}

/// Waits for a child, at most a minute: its exit code (none if a signal ended it) and stderr.
pub fn wait(mut child: Child) -> (Option<i32>, String) {
    use std::io::Read;
    let t0 = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            if let Some(mut e) = child.stderr.take() {
                let _ = e.read_to_string(&mut err);
            }
            return (status.code(), err);
        }
        if t0.elapsed() > Duration::from_secs(60) {
            let _ = child.kill();
            panic!("deforma did not stop within a minute");
        }
        std::thread::sleep(Duration::from_millis(10));
    }
}

/// A tmpfs of a given size mounted on a fresh folder, unmounted when dropped.
pub struct Tmpfs {
    pub dir: PathBuf,
}

impl Tmpfs {
    /// Mounts a tmpfs of `kib` KiB (needs root and `mount -t tmpfs`); none where it cannot.
    pub fn mount(name: &str, kib: u64) -> Option<Tmpfs> {
        let dir = fresh(name);
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
            .arg(&dir)
            .stderr(Stdio::null())
            .status()
            .map(|s| s.success())
            .unwrap_or(false);
        if ok {
            Some(Tmpfs { dir })
        } else {
            let _ = std::fs::remove_dir_all(&dir);
            None
        }
    }

    /// Fills the file system up with a file `name` in it, leaving about `free` bytes.
    pub fn fill(&self, name: &str, free: u64) {
        use std::io::Write;
        let path = self.dir.join(name);
        let mut f = std::fs::File::create(&path).unwrap();
        let block = vec![0xa5u8; 64 * 1024];
        let mut written = 0u64;
        loop {
            match f.write(&block) {
                Ok(0) | Err(_) => break,
                Ok(n) => written += n as u64,
            }
        }
        drop(f);
        let f = std::fs::OpenOptions::new().write(true).open(&path).unwrap();
        f.set_len(written.saturating_sub(free)).unwrap();
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let ok = Command::new("umount")
            .arg(&self.dir)
            .status()
            .map(|s| s.success())
            .unwrap_or(false);
        if !ok {
            let _ = Command::new("umount").arg("-l").arg(&self.dir).status();
        }
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}
