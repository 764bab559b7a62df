//! The points of a sensor_msgs/PointCloud2 (x, y, z as 32-bit floats, any layout around them), after checking
//! that its fields, sizes and data agree.

use rosrust_msg::sensor_msgs::{PointCloud2, PointField};

/// The finite points of `cloud` as flat x, y, z triples in its frame. Fails naming the problem when a field
/// is missing or not one FLOAT32, the layout does not fit the data, the data is big-endian, or no point is
/// finite.
pub fn xyz(cloud: &PointCloud2) -> Result<Vec<f32>, String> {
    let offset = |name: &str| -> Result<usize, String> {
        let field = cloud
            .fields
            .iter()
            .find(|f| f.name == name)
            .ok_or_else(|| format!("the cloud has no field '{name}'"))?;
        if field.datatype != PointField::FLOAT32 || field.count != 1 {
            return Err(format!(
                "field '{name}' is datatype {} x {}, not one FLOAT32 ({})",
                field.datatype,
                field.count,
                PointField::FLOAT32
            ));
        }
        let end = field.offset as usize + 4;
        if end > cloud.point_step as usize {
            return Err(format!(
                "field '{name}' at offset {} does not fit in a point of {} bytes",
                field.offset, cloud.point_step
            ));
        }
        Ok(field.offset as usize)
    };
    let offsets = [offset("x")?, offset("y")?, offset("z")?];
    if cloud.is_bigendian {
        return Err("the cloud is big-endian".into());
    }
    let (width, height) = (cloud.width as usize, cloud.height as usize);
    let (step, row) = (cloud.point_step as usize, cloud.row_step as usize);
    if width.checked_mul(step).is_none_or(|w| w > row) {
        return Err(format!(
            "row_step {row} is shorter than width {width} x point_step {step}"
        ));
    }
    if row.checked_mul(height) != Some(cloud.data.len()) {
        return Err(format!(
            "{} bytes of data for {height} rows of {row} bytes",
            cloud.data.len()
        ));
    }
    let mut xyz = Vec::with_capacity(3 * width * height);
    let read = |at: usize| f32::from_le_bytes(cloud.data[at..at + 4].try_into().expect("4 bytes"));
    for r in 0..height {
        for c in 0..width {
            let base = r * row + c * step;
            let p = offsets.map(|o| read(base + o));
            if p.iter().all(|v| v.is_finite()) {
                xyz.extend(p);
            }
        }
    }
    if xyz.is_empty() {
        return Err(format!("none of its {} points is finite", width * height));
    }
    Ok(xyz)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 2 × 2 cloud in PCL's XYZRGB layout (x, y, z at 0, 4, 8; rgb at 16; 32 bytes a point).
    fn cloud(points: [[f32; 3]; 4]) -> PointCloud2 {
        let field = |name: &str, offset: u32| PointField {
            name: name.into(),
            offset,
            datatype: PointField::FLOAT32,
            count: 1,
        };
        let mut data = Vec::new();
        for p in points {
            let mut point = [0u8; 32];
            for (k, v) in p.iter().enumerate() {
                point[4 * k..4 * k + 4].copy_from_slice(&v.to_le_bytes());
            }
            data.extend(point);
        }
        PointCloud2 {
            height: 2,
            width: 2,
            fields: vec![
                field("x", 0),
                field("y", 4),
                field("z", 8),
                field("rgb", 16),
            ],
            point_step: 32,
            row_step: 64,
            data,
            ..Default::default()
        }
    }

    #[test]
    fn finite_points_come_out_in_order() {
        let nan = f32::NAN;
        let c = cloud([
            [1.0, 2.0, 3.0],
            [nan, nan, nan],
            [4.0, 5.0, 6.0],
            [7.0, nan, 1.0],
        ]);
        assert_eq!(xyz(&c).unwrap(), vec![1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    }

    #[test]
    fn bad_clouds_are_refused_with_the_reason() {
        let nan = f32::NAN;
        let good = cloud([[1.0; 3]; 4]);
        let all_nan = cloud([[nan; 3]; 4]);
        assert!(xyz(&all_nan).unwrap_err().contains("none of its 4 points"));
        let mut no_z = good.clone();
        no_z.fields.retain(|f| f.name != "z");
        assert!(xyz(&no_z).unwrap_err().contains("no field 'z'"));
        let mut double = good.clone();
        double.fields[0].datatype = PointField::FLOAT64;
        assert!(xyz(&double).unwrap_err().contains("not one FLOAT32"));
        let mut outside = good.clone();
        outside.fields[1].offset = 30;
        assert!(xyz(&outside).unwrap_err().contains("does not fit"));
        let mut short = good.clone();
        short.data.truncate(100);
        assert!(xyz(&short).unwrap_err().contains("100 bytes of data"));
        let mut narrow = good.clone();
        narrow.row_step = 10;
        assert!(xyz(&narrow).unwrap_err().contains("row_step 10"));
        let mut big = good.clone();
        big.is_bigendian = true;
        assert!(xyz(&big).unwrap_err().contains("big-endian"));
        let mut huge = good;
        huge.width = u32::MAX;
        huge.point_step = u32::MAX;
        assert!(xyz(&huge).is_err());
    }
}
