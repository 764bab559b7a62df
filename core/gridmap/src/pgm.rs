//! Netpbm greyscale images (PGM, `P5` binary and `P2` plain), the image format of `map_saver`.

use crate::Error;
use std::path::Path;

/// A greyscale image, row 0 at the top as stored in the file.
#[derive(Clone, Debug, PartialEq)]
pub struct Gray {
    /// Number of columns.
    pub width: usize,
    /// Number of rows.
    pub height: usize,
    /// The largest value a pixel can take (255 for 8-bit images).
    pub maxval: u16,
    /// Row-major pixels, row 0 at the top.
    pub pixels: Vec<u16>,
}

/// Reads a PGM file (`P5` or `P2`, 8 or 16 bits per pixel).
pub fn read_pgm(path: &Path) -> Result<Gray, Error> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.into(),
        source,
    })?;
    parse_pgm(&bytes).map_err(|message| Error::Image {
        path: path.into(),
        message,
    })
}

/// Writes an 8-bit binary PGM (`P5`). Pixels above 255 are an error.
pub fn write_pgm(path: &Path, image: &Gray) -> Result<(), Error> {
    let image_error = |message: String| Error::Image {
        path: path.into(),
        message,
    };
    if image.maxval > 255 || image.pixels.iter().any(|&p| p > image.maxval) {
        return Err(image_error("only 8-bit images can be written".into()));
    }
    if image.pixels.len() != image.width * image.height {
        return Err(image_error(
            "pixel count does not match width × height".into(),
        ));
    }
    let mut out = format!("P5\n{} {}\n{}\n", image.width, image.height, image.maxval).into_bytes();
    out.extend(image.pixels.iter().map(|&p| p as u8));
    atomicfile::write_atomically(path, &out).map_err(|source| Error::Io {
        path: path.into(),
        source,
    })
}

/// Parses PGM bytes; the error says what was expected where.
fn parse_pgm(bytes: &[u8]) -> Result<Gray, String> {
    let mut pos = 0;
    let magic =
        next_token(bytes, &mut pos).ok_or("empty file: expected a PGM header (P5 or P2)")?;
    let binary = match magic {
        b"P5" => true,
        b"P2" => false,
        other => {
            return Err(format!(
            "not a PGM image: magic number {:?}, expected P5 or P2 (only PGM maps are supported)",
            String::from_utf8_lossy(&other[..other.len().min(8)])
        ))
        }
    };
    let mut header = |what: &str| -> Result<usize, String> {
        let tok =
            next_token(bytes, &mut pos).ok_or(format!("truncated header: expected {what}"))?;
        std::str::from_utf8(tok)
            .ok()
            .and_then(|s| s.parse::<usize>().ok())
            .ok_or(format!(
                "bad {what} {:?} in the header",
                String::from_utf8_lossy(tok)
            ))
    };
    let width = header("width")?;
    let height = header("height")?;
    let maxval = header("maximum value")?;
    if width == 0 || height == 0 {
        return Err(format!(
            "image is {width}×{height}: a map needs at least one cell"
        ));
    }
    if !(1..=65535).contains(&maxval) {
        return Err(format!("maximum value {maxval} outside 1..=65535"));
    }
    let n = width
        .checked_mul(height)
        .ok_or("image dimensions overflow")?;
    let pixels: Vec<u16> = if binary {
        pos += 1; // the single whitespace byte after maxval
        let depth = if maxval < 256 { 1 } else { 2 };
        let need = n * depth;
        let data = bytes.get(pos..).unwrap_or(&[]);
        if data.len() < need {
            return Err(format!(
                "truncated pixel data: {} of {need} bytes for {width}×{height}",
                data.len()
            ));
        }
        if depth == 1 {
            data[..n].iter().map(|&b| b as u16).collect()
        } else {
            data[..need]
                .chunks_exact(2)
                .map(|c| u16::from_be_bytes([c[0], c[1]]))
                .collect()
        }
    } else {
        (0..n)
            .map(|i| {
                let tok = next_token(bytes, &mut pos)
                    .ok_or(format!("truncated pixel data: {i} of {n} values"))?;
                std::str::from_utf8(tok)
                    .ok()
                    .and_then(|s| s.parse::<u16>().ok())
                    .ok_or(format!(
                        "bad pixel value {:?}",
                        String::from_utf8_lossy(tok)
                    ))
            })
            .collect::<Result<_, _>>()?
    };
    if let Some(bad) = pixels.iter().find(|&&p| p as usize > maxval) {
        return Err(format!(
            "pixel value {bad} above the maximum value {maxval}"
        ));
    }
    Ok(Gray {
        width,
        height,
        maxval: maxval as u16,
        pixels,
    })
}

/// The next whitespace-separated header token, skipping `#` comments to the end of the line.
fn next_token<'a>(bytes: &'a [u8], pos: &mut usize) -> Option<&'a [u8]> {
    loop {
        while *pos < bytes.len() && bytes[*pos].is_ascii_whitespace() {
            *pos += 1;
        }
        if *pos < bytes.len() && bytes[*pos] == b'#' {
            while *pos < bytes.len() && bytes[*pos] != b'\n' {
                *pos += 1;
            }
            continue;
        }
        break;
    }
    let start = *pos;
    while *pos < bytes.len() && !bytes[*pos].is_ascii_whitespace() {
        *pos += 1;
    }
    (*pos > start).then(|| &bytes[start..*pos])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_and_plain_parse_alike() {
        let p5 = parse_pgm(b"P5\n# made by hand\n3 2\n255\n\x00\x80\xff\x01\x02\x03").unwrap();
        let p2 = parse_pgm(b"P2 3 2 255\n0 128 255\n1 2 3\n").unwrap();
        assert_eq!(p5, p2);
        assert_eq!(p5.pixels, vec![0, 128, 255, 1, 2, 3]);
    }

    #[test]
    fn sixteen_bit_pixels_are_big_endian() {
        let g = parse_pgm(b"P5 1 1 65535\n\x01\x02").unwrap();
        assert_eq!(g.pixels, vec![0x0102]);
    }

    #[test]
    fn bad_images_say_what_is_wrong() {
        let e = parse_pgm(b"P5\n3 2\n255\n\x00\x01").unwrap_err();
        assert!(e.contains("truncated pixel data: 2 of 6"), "{e}");
        assert!(parse_pgm(b"\x89PNG\r\n").unwrap_err().contains("not a PGM"));
        assert!(parse_pgm(b"P5 3").unwrap_err().contains("expected height"));
        assert!(parse_pgm(b"P2 1 1 10\n11")
            .unwrap_err()
            .contains("above the maximum"));
        assert!(parse_pgm(b"P5 0 4 255\n")
            .unwrap_err()
            .contains("at least one cell"));
        assert!(parse_pgm(b"").unwrap_err().contains("empty file"));
    }
}
