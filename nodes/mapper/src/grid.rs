//! The mapper's outputs as messages: the revised occupancy grid (the static map with the octree's projection
//! over it) and the occupied voxels as markers.

use octomap_sys::{GridGeometry, Leaf};
use rosrust_msg::{geometry_msgs, nav_msgs, std_msgs, visualization_msgs};

/// The geometry of the static map, which the revised grid keeps; its origin must not be rotated.
pub fn geometry_of(map: &gridmap::OccupancyGrid) -> Result<GridGeometry, String> {
    if map.origin.yaw.abs() > 1e-6 {
        return Err(format!(
            "the static map's origin is rotated by {} rad; the mapper needs an axis-aligned map",
            map.origin.yaw
        ));
    }
    Ok(GridGeometry {
        origin: [map.origin.x, map.origin.y],
        resolution: map.resolution,
        width: map.width as u32,
        height: map.height as u32,
    })
}

/// The revised cells: the octree's projection where it observed the cell (not -1), else the static map's value
/// (unknown without a static map).
pub fn revise(static_cells: Option<&[i8]>, projected: &[i8]) -> Vec<i8> {
    match static_cells {
        Some(cells) => cells
            .iter()
            .zip(projected)
            .map(|(&s, &p)| if p == -1 { s } else { p })
            .collect(),
        None => projected.to_vec(),
    }
}

/// A nav_msgs/OccupancyGrid of `cells` over `geometry` in `header`'s frame.
pub fn grid_msg(
    geometry: &GridGeometry,
    cells: Vec<i8>,
    header: std_msgs::Header,
) -> nav_msgs::OccupancyGrid {
    nav_msgs::OccupancyGrid {
        info: nav_msgs::MapMetaData {
            map_load_time: header.stamp,
            resolution: geometry.resolution as f32,
            width: geometry.width,
            height: geometry.height,
            origin: geometry_msgs::Pose {
                position: geometry_msgs::Point {
                    x: geometry.origin[0],
                    y: geometry.origin[1],
                    z: 0.0,
                },
                orientation: geometry_msgs::Quaternion {
                    w: 1.0,
                    ..Default::default()
                },
            },
        },
        header,
        data: cells,
    }
}

/// The occupied leaves as cube lists, one marker per leaf size (namespace `occupied_voxels`, id = the size's
/// rank), coloured by height from blue (`z_low`) to red (`z_high`); a DELETEALL first clears sizes that are
/// gone.
pub fn markers(
    leaves: &[Leaf],
    header: &std_msgs::Header,
    z_low: f64,
    z_high: f64,
) -> visualization_msgs::MarkerArray {
    let mut sizes: Vec<f64> = leaves.iter().map(|l| l.size).collect();
    sizes.sort_by(f64::total_cmp);
    sizes.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut markers = vec![visualization_msgs::Marker {
        header: header.clone(),
        ns: "occupied_voxels".into(),
        action: visualization_msgs::Marker::DELETEALL as i32,
        ..Default::default()
    }];
    for (id, &size) in sizes.iter().enumerate() {
        let mine: Vec<&Leaf> = leaves
            .iter()
            .filter(|l| (l.size - size).abs() < 1e-9)
            .collect();
        let colour = |z: f64| {
            let t = ((z - z_low) / (z_high - z_low).max(1e-9)).clamp(0.0, 1.0) as f32;
            std_msgs::ColorRGBA {
                r: t,
                g: 0.3,
                b: 1.0 - t,
                a: 1.0,
            }
        };
        markers.push(visualization_msgs::Marker {
            header: header.clone(),
            ns: "occupied_voxels".into(),
            id: id as i32,
            type_: visualization_msgs::Marker::CUBE_LIST as i32,
            action: visualization_msgs::Marker::ADD as i32,
            pose: geometry_msgs::Pose {
                orientation: geometry_msgs::Quaternion {
                    w: 1.0,
                    ..Default::default()
                },
                ..Default::default()
            },
            scale: geometry_msgs::Vector3 {
                x: size,
                y: size,
                z: size,
            },
            color: colour(0.5 * (z_low + z_high)),
            points: mine
                .iter()
                .map(|l| geometry_msgs::Point {
                    x: l.centre[0],
                    y: l.centre[1],
                    z: l.centre[2],
                })
                .collect(),
            colors: mine.iter().map(|l| colour(l.centre[2])).collect(),
            frame_locked: false,
            ..Default::default()
        });
    }
    visualization_msgs::MarkerArray { markers }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gridmap::{OccupancyGrid, Pose2};

    #[test]
    fn the_projection_revises_the_static_map_where_it_saw_something() {
        let static_cells = [0, 100, -1, 0];
        let projected = [-1, 0, 100, 100];
        assert_eq!(
            revise(Some(&static_cells), &projected),
            vec![0, 0, 100, 100]
        );
        assert_eq!(revise(None, &projected), projected.to_vec());
    }

    #[test]
    fn rotated_static_maps_are_refused_and_messages_carry_the_geometry() {
        let mut map = OccupancyGrid::filled(4, 3, 0.05, 0);
        map.origin = Pose2 {
            x: -0.5,
            y: -1.5,
            yaw: 0.0,
        };
        let g = geometry_of(&map).unwrap();
        assert_eq!((g.width, g.height, g.origin), (4, 3, [-0.5, -1.5]));
        let msg = grid_msg(&g, vec![0; 12], std_msgs::Header::default());
        assert_eq!(
            (msg.info.width, msg.info.height, msg.data.len()),
            (4, 3, 12)
        );
        assert!((msg.info.resolution - 0.05).abs() < 1e-7 && msg.info.origin.position.y == -1.5);
        map.origin.yaw = 0.3;
        assert!(geometry_of(&map).unwrap_err().contains("rotated"));
    }

    #[test]
    fn markers_group_leaves_by_size() {
        let leaf = |z: f64, size: f64| Leaf {
            centre: [0.0, 0.0, z],
            size,
            probability: 0.9,
        };
        let m = markers(
            &[leaf(0.1, 0.05), leaf(1.0, 0.1), leaf(2.0, 0.05)],
            &std_msgs::Header::default(),
            0.0,
            2.0,
        );
        assert_eq!(m.markers.len(), 3);
        assert_eq!(
            m.markers[0].action,
            visualization_msgs::Marker::DELETEALL as i32
        );
        assert_eq!(m.markers[1].points.len(), 2);
        assert_eq!(m.markers[2].scale.x, 0.1);
        assert!(m.markers[1].colors[0].b > 0.9 && m.markers[1].colors[1].r > 0.9);
    }
}
