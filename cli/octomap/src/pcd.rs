//! The PCD files `objsearch-octomap` reads: fields x y z, FLOAT32, one value each, binary data, the sensor's
//! pose as the VIEWPOINT (PCD 0.7, as PCL writes it with `pcl::io::savePCDFileBinary`).

use octomap_sys::Pose;
use std::path::Path;

/// A cloud in its sensor's frame and the sensor's pose.
pub struct Cloud {
    /// x, y, z triples, non-finite ones included.
    pub xyz: Vec<f32>,
    /// Number of points (width × height).
    pub points: usize,
    /// The VIEWPOINT: the sensor's pose in the map.
    pub pose: Pose,
}

/// Reads a PCD file of that kind; an error naming the file and the problem otherwise.
pub fn read(path: &Path) -> Result<Cloud, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let bad = |why: String| format!("{}: {why}", path.display());
    let mut offset = 0;
    let mut fields = Vec::new();
    let (mut points, mut viewpoint) = (None, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    loop {
        let end = bytes[offset..]
            .iter()
            .position(|&b| b == b'\n')
            .ok_or_else(|| bad("the header has no DATA line".into()))?;
        let line = String::from_utf8_lossy(&bytes[offset..offset + end]).into_owned();
        offset += end + 1;
        let mut words = line.split_whitespace();
        let key = words.next().unwrap_or("");
        let rest: Vec<&str> = words.collect();
        match key {
            "FIELDS" | "SIZE" | "TYPE" | "COUNT" => fields.push((key.to_string(), rest.join(" "))),
            "POINTS" => {
                points = Some(
                    rest.first()
                        .and_then(|v| v.parse::<usize>().ok())
                        .ok_or_else(|| bad(format!("bad POINTS line {line:?}")))?,
                )
            }
            "VIEWPOINT" => {
                let v: Vec<f64> = rest.iter().filter_map(|v| v.parse().ok()).collect();
                viewpoint = v
                    .try_into()
                    .map_err(|_| bad(format!("VIEWPOINT needs 7 numbers: {line:?}")))?;
            }
            "DATA" => {
                if rest.first() != Some(&"binary") {
                    return Err(bad(format!("only binary data is read, not {line:?}")));
                }
                break;
            }
            _ => {}
        }
    }
    let expected = [
        ("FIELDS", "x y z"),
        ("SIZE", "4 4 4"),
        ("TYPE", "F F F"),
        ("COUNT", "1 1 1"),
    ];
    for (key, value) in expected {
        if !fields.iter().any(|(k, v)| k == key && v == value) {
            return Err(bad(format!("needs {key} {value}")));
        }
    }
    let points = points.ok_or_else(|| bad("the header has no POINTS line".into()))?;
    let data = &bytes[offset..];
    if data.len() != 12 * points {
        return Err(bad(format!(
            "{} bytes of data for {points} points of 12 bytes",
            data.len()
        )));
    }
    let xyz = data
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    let v = viewpoint;
    Ok(Cloud {
        xyz,
        points,
        pose: Pose {
            translation: [v[0], v[1], v[2]],
            rotation: [v[3], v[4], v[5], v[6]],
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pcd(header_extra: &str, points: usize, data: &[f32]) -> Vec<u8> {
        let mut bytes = format!(
            "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH {points}\nHEIGHT 1\n\
             {header_extra}POINTS {points}\nDATA binary\n"
        )
        .into_bytes();
        for v in data {
            bytes.extend(v.to_le_bytes());
        }
        bytes
    }

    #[test]
    fn reads_points_and_viewpoint_and_names_bad_files() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("c.pcd");
        let data = [1.0, 2.0, 3.0, f32::NAN, 0.0, 0.0];
        std::fs::write(&path, pcd("VIEWPOINT 1 2 3 0 1 0 0\n", 2, &data)).unwrap();
        let c = read(&path).unwrap();
        assert_eq!(c.points, 2);
        assert_eq!(&c.xyz[..3], &[1.0, 2.0, 3.0]);
        assert!(c.xyz[3].is_nan());
        assert_eq!(c.pose.translation, [1.0, 2.0, 3.0]);
        assert_eq!(c.pose.rotation, [0.0, 1.0, 0.0, 0.0]);

        let cases = [
            (pcd("", 3, &data), "24 bytes of data for 3 points"),
            (
                pcd("VIEWPOINT 1 2\n", 2, &data),
                "VIEWPOINT needs 7 numbers",
            ),
            (
                String::from_utf8(pcd("", 2, &[]))
                    .unwrap()
                    .replace("DATA binary", "DATA ascii")
                    .into_bytes(),
                "only binary data",
            ),
            (
                String::from_utf8(pcd("", 2, &[]))
                    .unwrap()
                    .replace("TYPE F F F", "TYPE U U U")
                    .into_bytes(),
                "needs TYPE F F F",
            ),
            (b"VERSION 0.7\n".to_vec(), "no DATA line"),
        ];
        for (bytes, expected) in cases {
            std::fs::write(&path, bytes).unwrap();
            let err = read(&path).err().unwrap();
            assert!(err.contains(expected) && err.contains("c.pcd"), "{err}");
        }
        assert!(read(&dir.path().join("missing.pcd"))
            .err()
            .unwrap()
            .contains("cannot read"));
    }
}
