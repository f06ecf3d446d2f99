//! Writing frames read back from the frame buffer: binary PPM (trivial to read back in tests)
//! and PNG.

/// An RGB image, rows top-down.
#[derive(Debug, Clone, PartialEq)]
pub struct Rgb {
    /// Width, pixels.
    pub width: usize,
    /// Height, pixels.
    pub height: usize,
    /// `width * height * 3` bytes, rows top-down.
    pub data: Vec<u8>,
}

impl Rgb {
    /// The pixel at column x, row y (top-down).
    pub fn pixel(&self, x: usize, y: usize) -> [u8; 3] {
        let o = (y * self.width + x) * 3;
        [self.data[o], self.data[o + 1], self.data[o + 2]]
    }

    /// The PPM (P6) encoding.
    pub fn to_ppm(&self) -> Vec<u8> {
        let mut out = format!("P6\n{} {}\n255\n", self.width, self.height).into_bytes();
        out.extend_from_slice(&self.data);
        out
    }

    /// Reads a binary PPM (P6, maxval 255) as written by [`Rgb::to_ppm`].
    pub fn from_ppm(bytes: &[u8]) -> Result<Rgb, String> {
        let mut fields = Vec::new();
        let mut pos = 0;
        while fields.len() < 4 {
            while pos < bytes.len() && bytes[pos].is_ascii_whitespace() {
                pos += 1;
            }
            let start = pos;
            while pos < bytes.len() && !bytes[pos].is_ascii_whitespace() {
                pos += 1;
            }
            if start == pos {
                return Err("truncated PPM header".into());
            }
            fields.push(String::from_utf8_lossy(&bytes[start..pos]).into_owned());
        }
        pos += 1;
        if fields[0] != "P6" || fields[3] != "255" {
            return Err(format!("not a P6/255 PPM: {fields:?}"));
        }
        let width: usize = fields[1].parse().map_err(|_| "bad PPM width")?;
        let height: usize = fields[2].parse().map_err(|_| "bad PPM height")?;
        let data = bytes
            .get(pos..pos + width * height * 3)
            .ok_or("truncated PPM data")?
            .to_vec();
        Ok(Rgb {
            width,
            height,
            data,
        })
    }

    /// The PNG encoding (8-bit RGB).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn to_png(&self) -> Result<Vec<u8>, String> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, self.width as u32, self.height as u32);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut w = enc.write_header().map_err(|e| e.to_string())?;
        w.write_image_data(&self.data).map_err(|e| e.to_string())?;
        w.finish().map_err(|e| e.to_string())?;
        Ok(out)
    }

    /// Writes PNG or PPM, by the path's extension, whole or not at all.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn save(&self, path: &std::path::Path) -> Result<(), String> {
        let bytes = match path.extension().and_then(|e| e.to_str()) {
            Some("png") => self.to_png()?,
            Some("ppm") => self.to_ppm(),
            _ => {
                return Err(format!(
                    "--screenshot {}: must end in .png or .ppm",
                    path.display()
                ))
            }
        };
        let tmp = path.with_extension("partial");
        use std::io::Write;
        let write = || -> std::io::Result<()> {
            let mut f = std::fs::File::create(&tmp)?;
            f.write_all(&bytes)?;
            f.sync_all()?;
            std::fs::rename(&tmp, path)
        };
        write().map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            format!("cannot write {}: {e}", path.display())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ppm_round_trips() {
        let img = Rgb {
            width: 3,
            height: 2,
            data: (0..18).collect(),
        };
        assert_eq!(Rgb::from_ppm(&img.to_ppm()).unwrap(), img);
        assert_eq!(img.pixel(2, 1), [15, 16, 17]);
    }
}
