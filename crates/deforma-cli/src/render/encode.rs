//! Encoders: PNG frames, an animated GIF, and MP4 through the system's `ffmpeg`. Each writes
//! into the run's staged output folder as the run goes (`crate::output`), so memory does not
//! grow with the run's length; an MP4 is read back and checked before it counts as written.

use std::fs::File;
use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::{Arc, Mutex};

use super::raster::Image;
use crate::error::Failure;
use crate::output::{watch_child, ChildGuard, Staged};

/// Writes one image as a PNG file into `w`.
pub fn write_png(img: &Image, w: impl Write) -> Result<(), png::EncodingError> {
    let mut enc = png::Encoder::new(w, img.width as u32, img.height as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.set_compression(png::Compression::Fast);
    let mut w = enc.write_header()?;
    w.write_image_data(&img.rgb)?;
    w.finish()
}

/// Colours of the GIF palette (the 256th index is kept for "unchanged since the last frame").
const PALETTE: usize = 255;
const TRANSPARENT: u8 = 255;

/// An animated GIF being gathered. Frames are kept at 15 bits per pixel (5 per channel) so that
/// one palette can be made at the end from every frame's colours (median cut over their
/// histogram); then each frame after the first stores only the rectangle that changed, with
/// unchanged pixels transparent, which keeps a mostly still picture (the goal net's
/// background) small. The kept frames wait in a working file of the run's temporary folder
/// (2 bytes a pixel a frame, on disk), read back one at a time when the GIF is written: memory
/// holds two frames, whatever the run's length.
pub struct GifBuilder {
    width: usize,
    height: usize,
    /// Each frame as its delay (centiseconds, u16) and its pixels (u16 each), little-endian.
    spool: BufWriter<File>,
    spool_path: PathBuf,
    /// The GIF as the user will see it, for messages.
    shown: PathBuf,
    frames: usize,
    histogram: Vec<u32>,
    /// One frame's record, reused.
    record: Vec<u8>,
}

fn pack(r: u8, g: u8, b: u8) -> u16 {
    ((r as u16 >> 3) << 10) | ((g as u16 >> 3) << 5) | (b as u16 >> 3)
}

fn unpack(c: u16) -> [f64; 3] {
    // The centre of the 5-bit bin, in 8-bit units.
    let ch = |v: u16| ((v & 31) as f64) * 8.0 + 4.0;
    [ch(c >> 10), ch(c >> 5), ch(c)]
}

impl GifBuilder {
    /// A GIF of `width × height` pixels, its frames kept in the working file `spool` until
    /// [`GifBuilder::finish`]; `shown` names the GIF in messages.
    pub fn new(
        width: usize,
        height: usize,
        spool: PathBuf,
        shown: PathBuf,
    ) -> Result<GifBuilder, Failure> {
        let file = File::create(&spool).map_err(|e| spool_error(&shown, e))?;
        Ok(GifBuilder {
            width,
            height,
            spool: BufWriter::with_capacity(256 * 1024, file),
            spool_path: spool,
            shown,
            frames: 0,
            histogram: vec![0; 1 << 15],
            record: Vec::with_capacity(2 + 2 * width * height),
        })
    }

    /// Adds a frame shown for `delay` centiseconds.
    pub fn push(&mut self, img: &Image, delay: u16) -> Result<(), Failure> {
        self.record.clear();
        self.record.extend_from_slice(&delay.max(1).to_le_bytes());
        for c in img.rgb.chunks_exact(3) {
            let c = pack(c[0], c[1], c[2]);
            self.histogram[c as usize] += 1;
            self.record.extend_from_slice(&c.to_le_bytes());
        }
        self.spool
            .write_all(&self.record)
            .map_err(|e| spool_error(&self.shown, e))?;
        self.frames += 1;
        Ok(())
    }

    /// Frames added so far.
    pub fn len(&self) -> usize {
        self.frames
    }

    /// Writes the GIF file, looping forever, into `out`.
    pub fn finish(self, mut out: Staged) -> Result<(), Failure> {
        let GifBuilder {
            width: w,
            height: h,
            spool,
            spool_path,
            shown,
            frames,
            histogram,
            mut record,
        } = self;
        let spool = spool
            .into_inner()
            .map_err(|e| spool_error(&shown, e.error()))?;
        drop(spool);
        let reread = |e: std::io::Error| {
            Failure::Runtime(format!(
                "cannot read back the frames of {} from {}: {e}",
                shown.display(),
                spool_path.display()
            ))
        };
        let mut frames_in =
            BufReader::with_capacity(256 * 1024, File::open(&spool_path).map_err(reread)?);
        let palette = median_cut(&histogram, PALETTE);
        // Nearest palette entry for every colour that occurs.
        let mut lut = vec![0u8; 1 << 15];
        for (c, &n) in histogram.iter().enumerate() {
            if n > 0 {
                let p = unpack(c as u16);
                let mut best = (f64::INFINITY, 0usize);
                for (k, q) in palette.iter().enumerate() {
                    let d = (p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2);
                    if d < best.0 {
                        best = (d, k);
                    }
                }
                lut[c] = best.1 as u8;
            }
        }
        let mut flat = Vec::with_capacity(256 * 3);
        for q in &palette {
            flat.extend(q.iter().map(|v| v.round().clamp(0.0, 255.0) as u8));
        }
        flat.resize(256 * 3, 0);
        let encoded = {
            let err = |e: gif::EncodingError| match e {
                gif::EncodingError::Io(e) => out_error(&shown, e),
                e => Failure::Runtime(format!("GIF encoding failed: {e}")),
            };
            let mut enc =
                gif::Encoder::new(out.writer(), w as u16, h as u16, &flat).map_err(err)?;
            enc.set_repeat(gif::Repeat::Infinite).map_err(err)?;
            let mut prev: Option<Vec<u8>> = None;
            // (frame, delay) pending: identical frames extend the pending one's delay.
            let mut pending: Option<gif::Frame<'static>> = None;
            record.resize(2 + 2 * w * h, 0);
            let bar = crate::progress::Bar::new("run.gif", frames as u64, "frames encoded");
            for _ in 0..frames {
                frames_in.read_exact(&mut record).map_err(reread)?;
                let delay = u16::from_le_bytes([record[0], record[1]]);
                let idx: Vec<u8> = record[2..]
                    .chunks_exact(2)
                    .map(|c| lut[u16::from_le_bytes([c[0], c[1]]) as usize])
                    .collect();
                let frame = match &prev {
                    None => Some(gif::Frame {
                        width: w as u16,
                        height: h as u16,
                        buffer: idx.clone().into(),
                        delay,
                        dispose: gif::DisposalMethod::Keep,
                        ..gif::Frame::default()
                    }),
                    Some(p) => changed_rect(p, &idx, w, h).map(|(x0, y0, x1, y1)| {
                        let mut buf = Vec::with_capacity((x1 - x0) * (y1 - y0));
                        for y in y0..y1 {
                            for x in x0..x1 {
                                let i = y * w + x;
                                buf.push(if idx[i] == p[i] { TRANSPARENT } else { idx[i] });
                            }
                        }
                        gif::Frame {
                            left: x0 as u16,
                            top: y0 as u16,
                            width: (x1 - x0) as u16,
                            height: (y1 - y0) as u16,
                            buffer: buf.into(),
                            delay,
                            transparent: Some(TRANSPARENT),
                            dispose: gif::DisposalMethod::Keep,
                            ..gif::Frame::default()
                        }
                    }),
                };
                match frame {
                    Some(f) => {
                        if let Some(done) = pending.replace(f) {
                            enc.write_frame(&done).map_err(err)?;
                        }
                    }
                    None => {
                        if let Some(p) = pending.as_mut() {
                            p.delay = p.delay.saturating_add(delay);
                        }
                    }
                }
                prev = Some(idx);
                bar.inc(1);
            }
            if let Some(done) = pending {
                enc.write_frame(&done).map_err(err)?;
            }
            bar.finish();
            enc.into_inner()
                .map(|_| ())
                .map_err(|e| out_error(&shown, e))
        };
        let _ = std::fs::remove_file(&spool_path);
        encoded?;
        out.finish()
    }
}

fn spool_error(shown: &Path, e: impl std::fmt::Display) -> Failure {
    Failure::Runtime(format!(
        "cannot write {} (its frames, kept in a temporary folder beside it until the end): {e}",
        shown.display()
    ))
}

fn out_error(shown: &Path, e: impl std::fmt::Display) -> Failure {
    Failure::Runtime(format!("cannot write {}: {e}", shown.display()))
}

/// The bounding box `[x0, x1) × [y0, y1)` of the pixels that differ, if any.
fn changed_rect(a: &[u8], b: &[u8], w: usize, h: usize) -> Option<(usize, usize, usize, usize)> {
    let (mut x0, mut y0, mut x1, mut y1) = (w, h, 0, 0);
    for y in 0..h {
        let (ra, rb) = (&a[y * w..(y + 1) * w], &b[y * w..(y + 1) * w]);
        if ra == rb {
            continue;
        }
        let first = ra.iter().zip(rb).position(|(p, q)| p != q).unwrap_or(0);
        let last = w - ra
            .iter()
            .rev()
            .zip(rb.iter().rev())
            .position(|(p, q)| p != q)
            .unwrap_or(0);
        x0 = x0.min(first);
        x1 = x1.max(last);
        y0 = y0.min(y);
        y1 = y + 1;
    }
    (x1 > x0).then_some((x0, y0, x1, y1))
}

/// A palette of at most `n` colours for a histogram over 15-bit colours, by median cut: the
/// box whose longest side, weighted by the square root of its pixel count, is largest is split
/// at its weighted median along that side, until there are `n` boxes; each box gives its
/// weighted mean colour.
pub fn median_cut(histogram: &[u32], n: usize) -> Vec<[f64; 3]> {
    let colours: Vec<(u16, u32)> = histogram
        .iter()
        .enumerate()
        .filter(|(_, &c)| c > 0)
        .map(|(i, &c)| (i as u16, c))
        .collect();
    if colours.is_empty() {
        return vec![[0.0; 3]];
    }
    let chan = |c: u16, a: usize| ((c >> (10 - 5 * a)) & 31) as i32;
    let mut boxes: Vec<Vec<(u16, u32)>> = vec![colours];
    while boxes.len() < n {
        let mut best: Option<(f64, usize, usize)> = None;
        for (bi, b) in boxes.iter().enumerate() {
            if b.len() < 2 {
                continue;
            }
            let count: u64 = b.iter().map(|c| c.1 as u64).sum();
            for a in 0..3 {
                let lo = b.iter().map(|c| chan(c.0, a)).min().unwrap_or(0);
                let hi = b.iter().map(|c| chan(c.0, a)).max().unwrap_or(0);
                let score = (hi - lo) as f64 * (count as f64).sqrt();
                if hi > lo && best.is_none_or(|x| score > x.0) {
                    best = Some((score, bi, a));
                }
            }
        }
        let Some((_, bi, a)) = best else { break };
        let mut b = boxes.swap_remove(bi);
        b.sort_by_key(|c| chan(c.0, a));
        let total: u64 = b.iter().map(|c| c.1 as u64).sum();
        let mut acc = 0u64;
        let mut cut = 1;
        for (k, c) in b.iter().enumerate() {
            acc += c.1 as u64;
            if acc * 2 >= total {
                cut = (k + 1).clamp(1, b.len() - 1);
                break;
            }
        }
        let rest = b.split_off(cut);
        boxes.push(b);
        boxes.push(rest);
    }
    boxes
        .iter()
        .map(|b| {
            let total: f64 = b.iter().map(|c| c.1 as f64).sum();
            let mut m = [0.0; 3];
            for &(c, k) in b {
                let p = unpack(c);
                for a in 0..3 {
                    m[a] += p[a] * k as f64 / total;
                }
            }
            m
        })
        .collect()
}

/// The message for a missing `ffmpeg`.
pub fn ffmpeg_missing() -> Failure {
    Failure::Runtime(
        "--render mp4 needs the program `ffmpeg`, which was not found on PATH; install it \
         (Debian/Ubuntu: `apt-get install ffmpeg`, macOS: `brew install ffmpeg`), or use --render gif or --render png"
            .to_string(),
    )
}

/// An MP4 being encoded by a child `ffmpeg` that reads raw RGB frames on its standard input
/// and writes H.264 straight into the run's staged `run.mp4` (the output folder only ever sees
/// a complete file, and nothing goes to the system's temporary directory). ffmpeg's exit status
/// is not trusted alone: the file is read back ([`check_mp4`]) before it counts as written.
pub struct Mp4Pipe {
    child: Arc<Mutex<Child>>,
    /// Stops ffmpeg if a signal comes.
    _watch: ChildGuard,
    stdin: Option<ChildStdin>,
    stderr: Option<std::thread::JoinHandle<String>>,
    file: PathBuf,
    shown: PathBuf,
    frames: u64,
}

impl Mp4Pipe {
    /// Starts `ffmpeg` for `width × height` frames at `fps`, writing `file` (`shown` names it in
    /// messages).
    pub fn start(
        width: usize,
        height: usize,
        fps: f64,
        file: PathBuf,
        shown: PathBuf,
    ) -> Result<Mp4Pipe, Failure> {
        let spawned = Command::new("ffmpeg")
            .args([
                "-hide_banner",
                "-loglevel",
                "error",
                "-nostdin",
                "-y",
                "-f",
                "rawvideo",
                "-pix_fmt",
                "rgb24",
            ])
            .args([
                "-s",
                &format!("{width}x{height}"),
                "-framerate",
                &format!("{fps}"),
                "-i",
                "pipe:0",
            ])
            // H.264 in yuv420p needs even sides: pad by one pixel where needed.
            .args([
                "-vf",
                "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                "-c:v",
                "libx264",
                "-pix_fmt",
                "yuv420p",
            ])
            .args(["-crf", "20", "-preset", "medium", "-movflags", "+faststart"])
            .arg(&file)
            .stdin(Stdio::piped())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn();
        let mut child = match spawned {
            Ok(c) => c,
            Err(e) => {
                return Err(if e.kind() == std::io::ErrorKind::NotFound {
                    ffmpeg_missing()
                } else {
                    Failure::Runtime(format!("cannot start ffmpeg: {e}"))
                });
            }
        };
        let stdin = child.stdin.take();
        let stderr = child.stderr.take().map(|mut s| {
            std::thread::spawn(move || {
                let mut text = String::new();
                let _ = s.read_to_string(&mut text);
                text
            })
        });
        let child = Arc::new(Mutex::new(child));
        Ok(Mp4Pipe {
            _watch: watch_child(child.clone()),
            child,
            stdin,
            stderr,
            file,
            shown,
            frames: 0,
        })
    }

    /// Sends one frame.
    pub fn push(&mut self, img: &Image) -> Result<(), Failure> {
        let ok = self.stdin.as_mut().map(|s| s.write_all(&img.rgb));
        match ok {
            Some(Ok(())) => {
                self.frames += 1;
                Ok(())
            }
            _ => {
                self.stdin = None;
                let _ = self.wait();
                Err(self.fail("ffmpeg stopped reading frames"))
            }
        }
    }

    /// Waits for ffmpeg to exit, without holding it from a signal's clean-up meanwhile.
    fn wait(&self) -> std::io::Result<std::process::ExitStatus> {
        loop {
            let polled = self
                .child
                .lock()
                .unwrap_or_else(|e| e.into_inner())
                .try_wait()?;
            if let Some(status) = polled {
                return Ok(status);
            }
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
    }

    fn fail(&mut self, what: &str) -> Failure {
        let log = self
            .stderr
            .take()
            .and_then(|h| h.join().ok())
            .unwrap_or_default();
        Failure::Runtime(format!("{what}: {}", log.trim()))
    }

    /// Closes the pipe, waits for ffmpeg and checks the file it wrote; returns its size.
    pub fn finish(mut self) -> Result<u64, Failure> {
        drop(self.stdin.take());
        let status = self
            .wait()
            .map_err(|e| Failure::Runtime(format!("waiting for ffmpeg: {e}")))?;
        if !status.success() {
            return Err(self.fail(&format!("ffmpeg failed ({status})")));
        }
        let log = self
            .stderr
            .take()
            .and_then(|h| h.join().ok())
            .unwrap_or_default();
        let size = check_mp4(&self.file, self.frames).map_err(|e| {
            let log = log.trim();
            Failure::Runtime(format!(
                "ffmpeg exited 0 but {} is not a whole MP4: {e}{}",
                self.shown.display(),
                if log.is_empty() {
                    String::new()
                } else {
                    format!(" (ffmpeg said: {log})")
                }
            ))
        })?;
        File::open(&self.file)
            .and_then(|f| f.sync_all())
            .map_err(|e| out_error(&self.shown, e))?;
        Ok(size)
    }
}

impl Drop for Mp4Pipe {
    fn drop(&mut self) {
        // An abandoned encode (the run failed): stop ffmpeg (its file goes with the run's
        // temporary folder).
        if self.stdin.is_some() {
            drop(self.stdin.take());
            let mut c = self.child.lock().unwrap_or_else(|e| e.into_inner());
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}

/// Reads back an MP4 file that should hold `frames` video frames: its top-level boxes must tile
/// the file exactly (a file cut short by a full disk ends inside one) and include `ftyp`,
/// `mdat` and `moov` (the index a player needs, written last); where `ffprobe` is installed, it
/// must also find exactly `frames` packets in the video stream. Returns the file's size.
pub fn check_mp4(path: &Path, frames: u64) -> Result<u64, String> {
    let mut f = File::open(path).map_err(|e| format!("cannot open it: {e}"))?;
    let len = f.metadata().map_err(|e| e.to_string())?.len();
    let mut seen = Vec::new();
    let mut pos = 0u64;
    let mut head = BufReader::new(&mut f);
    while pos < len {
        use std::io::Seek;
        head.seek(std::io::SeekFrom::Start(pos))
            .map_err(|e| e.to_string())?;
        let mut h = [0u8; 16];
        let short = |what: &str| format!("{len} bytes, cut short {what} at byte {pos}");
        if len - pos < 8 {
            return Err(short("inside a box header"));
        }
        head.read_exact(&mut h[..8]).map_err(|e| e.to_string())?;
        let size32 = u32::from_be_bytes([h[0], h[1], h[2], h[3]]) as u64;
        let kind = String::from_utf8_lossy(&h[4..8]).into_owned();
        let (size, header) = match size32 {
            0 => (len - pos, 8),
            1 => {
                if len - pos < 16 {
                    return Err(short("inside a box header"));
                }
                head.read_exact(&mut h[8..16]).map_err(|e| e.to_string())?;
                (
                    u64::from_be_bytes(h[8..16].try_into().expect("8 bytes")),
                    16,
                )
            }
            s => (s, 8),
        };
        if size < header || size > len - pos {
            return Err(short(&format!(
                "in its `{kind}` box ({size} bytes from byte {pos})"
            )));
        }
        seen.push(kind);
        pos += size;
    }
    for need in ["ftyp", "mdat", "moov"] {
        if !seen.iter().any(|k| k == need) {
            return Err(format!(
                "{len} bytes and no `{need}` box (boxes: {})",
                seen.join(", ")
            ));
        }
    }
    let probe = Command::new("ffprobe")
        .args([
            "-v",
            "error",
            "-select_streams",
            "v:0",
            "-count_packets",
            "-show_entries",
            "stream=nb_read_packets",
            "-of",
            "csv=p=0",
        ])
        .arg(path)
        .stdin(Stdio::null())
        .output();
    match probe {
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
        Err(e) => return Err(format!("cannot run ffprobe: {e}")),
        Ok(o) if !o.status.success() => {
            return Err(format!(
                "ffprobe cannot read it: {}",
                String::from_utf8_lossy(&o.stderr).trim()
            ))
        }
        Ok(o) => {
            let text = String::from_utf8_lossy(&o.stdout);
            let found: Option<u64> = text.trim().trim_end_matches(',').parse().ok();
            if found != Some(frames) {
                return Err(format!(
                    "ffprobe finds {} video frames in it, {frames} were encoded",
                    text.trim()
                ));
            }
        }
    }
    Ok(len)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_cut_keeps_distinct_colours_apart() {
        let mut h = vec![0u32; 1 << 15];
        h[pack(255, 0, 0) as usize] = 1000;
        h[pack(0, 0, 255) as usize] = 10;
        h[pack(0, 255, 0) as usize] = 1;
        let p = median_cut(&h, 8);
        assert_eq!(p.len(), 3);
        for want in [[255.0, 0.0, 0.0], [0.0, 0.0, 255.0], [0.0, 255.0, 0.0]] {
            assert!(
                p.iter()
                    .any(|q| (0..3).all(|a| (q[a] - want[a]).abs() < 8.0)),
                "{want:?} in {p:?}"
            );
        }
    }

    #[test]
    fn changed_rect_bounds_the_differences() {
        let a = vec![0u8; 12];
        let mut b = a.clone();
        assert_eq!(changed_rect(&a, &b, 4, 3), None);
        b[4 + 1] = 1;
        b[8 + 2] = 1;
        assert_eq!(changed_rect(&a, &b, 4, 3), Some((1, 1, 3, 3)));
    }
}
