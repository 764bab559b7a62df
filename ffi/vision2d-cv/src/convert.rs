//! Camera buffers (as `sensor_msgs/Image` carries them: encoding, width, height, row step, bytes) into OpenCV
//! `Mat`s, with every malformed buffer refused naming what is wrong; image files read with `imgcodecs`; and a
//! `Mat` seen as `core/vision2d`'s gray buffer.

use crate::Error;
use opencv::core::{Mat, Scalar, CV_8UC1, CV_8UC3, CV_8UC4};
use opencv::prelude::*;
use opencv::{imgcodecs, imgproc};
use vision2d::GrayView;

/// The encodings [`bgr_from_raw`] accepts, with their channels.
const ENCODINGS: [(&str, i32); 5] = [
    ("bgr8", 3),
    ("rgb8", 3),
    ("mono8", 1),
    ("bgra8", 4),
    ("rgba8", 4),
];

/// A BGR `Mat` (`CV_8UC3`) from a camera buffer: `height` rows of `width` pixels, `step` bytes apart, in
/// `encoding` (bgr8, rgb8, mono8, bgra8, rgba8). Fails naming the problem for an unknown encoding, an empty
/// image, a step shorter than a row, or too few bytes.
pub fn bgr_from_raw(
    encoding: &str,
    width: u32,
    height: u32,
    step: u32,
    data: &[u8],
) -> Result<Mat, Error> {
    let Some(&(_, channels)) = ENCODINGS.iter().find(|(e, _)| *e == encoding) else {
        return Err(Error::BadImage(format!(
            "encoding {encoding:?} is not one of {:?}",
            ENCODINGS.map(|e| e.0)
        )));
    };
    if width == 0 || height == 0 || data.is_empty() {
        return Err(Error::BadImage(format!(
            "empty image ({width}x{height}, {} bytes)",
            data.len()
        )));
    }
    let row = width as usize * channels as usize;
    if (step as usize) < row {
        return Err(Error::BadImage(format!(
            "step {step} is shorter than a row of {width} {encoding} pixels ({row} bytes)"
        )));
    }
    let needed = step as usize * (height as usize - 1) + row;
    if data.len() < needed {
        return Err(Error::BadImage(format!(
            "{} bytes for {width}x{height} {encoding} with step {step}, need {needed}",
            data.len()
        )));
    }
    let typ = match channels {
        1 => CV_8UC1,
        3 => CV_8UC3,
        _ => CV_8UC4,
    };
    let mut raw =
        Mat::new_rows_cols_with_default(height as i32, width as i32, typ, Scalar::all(0.0))?;
    {
        let bytes = raw.data_bytes_mut()?;
        for (y, out) in bytes.chunks_exact_mut(row).enumerate() {
            let start = y * step as usize;
            out.copy_from_slice(&data[start..start + row]);
        }
    }
    let code = match encoding {
        "bgr8" => return Ok(raw),
        "rgb8" => imgproc::COLOR_RGB2BGR,
        "mono8" => imgproc::COLOR_GRAY2BGR,
        "bgra8" => imgproc::COLOR_BGRA2BGR,
        _ => imgproc::COLOR_RGBA2BGR,
    };
    let mut bgr = Mat::default();
    imgproc::cvt_color(&raw, &mut bgr, code, 0)?;
    Ok(bgr)
}

/// Reads an image file as BGR; fails naming the file when OpenCV cannot read it.
pub fn read_bgr(path: &std::path::Path) -> Result<Mat, Error> {
    let name = path.display().to_string();
    let image =
        imgcodecs::imread(&name, imgcodecs::IMREAD_COLOR).map_err(|e| Error::ReadImage {
            path: name.clone(),
            detail: format!(": {e}"),
        })?;
    if image.empty() {
        return Err(Error::ReadImage {
            path: name,
            detail: " (missing, or not an image OpenCV can decode)".into(),
        });
    }
    Ok(image)
}

/// The gray version of a BGR image.
pub fn gray(bgr: &Mat) -> Result<Mat, Error> {
    let mut out = Mat::default();
    imgproc::cvt_color(bgr, &mut out, imgproc::COLOR_BGR2GRAY, 0)?;
    Ok(out)
}

/// An 8-bit one-channel `Mat` as `core/vision2d`'s gray buffer (no copy; the row stride is the `Mat`'s step).
pub fn gray_view(mat: &Mat) -> Result<GrayView<'_>, Error> {
    if mat.typ() != CV_8UC1 {
        return Err(Error::BadImage(format!(
            "expected an 8-bit gray Mat, got type {}",
            mat.typ()
        )));
    }
    let (w, h) = (mat.cols() as usize, mat.rows() as usize);
    let stride = mat.step1(0)?;
    let bytes = if h == 0 {
        &[][..]
    } else {
        // SAFETY: the Mat owns h rows of `stride` bytes (the last only `w`), alive as long as `mat`.
        unsafe { std::slice::from_raw_parts(mat.data(), (h - 1) * stride + w) }
    };
    Ok(GrayView::new(bytes, w, h, stride)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rgb_rows_with_padding_become_bgr() {
        // 2x2 rgb8, step 8 (2 bytes of padding per row).
        let data = [
            10, 20, 30, 40, 50, 60, 0, 0, //
            70, 80, 90, 100, 110, 120, 0, 0,
        ];
        let bgr = bgr_from_raw("rgb8", 2, 2, 8, &data).unwrap();
        assert_eq!((bgr.cols(), bgr.rows(), bgr.typ()), (2, 2, CV_8UC3));
        assert_eq!(
            bgr.data_bytes().unwrap(),
            &[30, 20, 10, 60, 50, 40, 90, 80, 70, 120, 110, 100]
        );
        let g = gray(&bgr).unwrap();
        assert_eq!(gray_view(&g).unwrap().width(), 2);
    }

    #[test]
    fn malformed_buffers_name_the_problem() {
        let data = vec![0u8; 12];
        let cases = [
            (bgr_from_raw("32FC1", 2, 2, 6, &data), "encoding"),
            (bgr_from_raw("rgb8", 0, 2, 6, &data), "empty"),
            (bgr_from_raw("rgb8", 2, 2, 6, &[]), "empty"),
            (bgr_from_raw("rgb8", 2, 2, 5, &data), "step"),
            (bgr_from_raw("rgb8", 2, 3, 6, &data), "need 18"),
        ];
        for (result, word) in cases {
            let message = result.unwrap_err().to_string();
            assert!(message.contains(word), "{message:?} should say {word:?}");
        }
        assert!(bgr_from_raw("mono8", 3, 4, 3, &data).is_ok());
    }
}
