//! `belief_markers`: draws object beliefs for rviz.
//!
//! Usage: `belief_markers [beliefs:=…] [markers:=…] [_bar_height:=1.0]`. Subscribes `beliefs`
//! (objsearch_msgs/BeliefArray: remap it to `object_beliefs` for the semantic map's view, or to
//! `planner_beliefs` for the room planner's) and publishes, latched, `markers` (visualization_msgs/MarkerArray):
//! at every place, one bar per object whose height is the probability that the object is there (`~bar_height`
//! metres for certainty), and a label listing the place and each object's probability, marking the
//! planner's committed answers. Every message replaces all markers of the one before. A belief whose lists do
//! not line up, or whose probabilities are not in [0, 1], is skipped with a warning naming it; places without a
//! position (NaN) are not drawn.

use std::collections::BTreeMap;
use std::process::ExitCode;

use rosrust_msg::{geometry_msgs, objsearch_msgs, std_msgs, visualization_msgs};

fn main() -> ExitCode {
    node_support::run("belief_markers", run)
}

fn run() -> Result<(), String> {
    node_support::init("belief_markers")?;
    let bar_height = node_support::positive("~bar_height", 1.0)?;
    let mut markers =
        rosrust::publish("markers", 1).map_err(|e| format!("cannot advertise markers: {e}"))?;
    markers.set_latching(true);
    let _beliefs = rosrust::subscribe("beliefs", 5, move |msg: objsearch_msgs::BeliefArray| {
        if let Err(e) = markers.send(draw(&msg, bar_height)) {
            rosrust::ros_err!("belief_markers: cannot publish markers: {e}");
        }
    })
    .map_err(|e| format!("cannot subscribe to beliefs: {e}"))?;
    rosrust::spin();
    Ok(())
}

/// What is drawn at one place: its position and, per object, (probability, committed there).
struct Place {
    position: geometry_msgs::Point,
    objects: Vec<(String, f64, bool)>,
}

/// The markers of one belief message: a DELETEALL first, then bars and labels.
fn draw(msg: &objsearch_msgs::BeliefArray, bar_height: f64) -> visualization_msgs::MarkerArray {
    let mut places: BTreeMap<(String, String), Place> = BTreeMap::new();
    let mut objects: Vec<String> = Vec::new();
    for b in &msg.beliefs {
        if let Err(why) = check(b) {
            rosrust::ros_warn!(
                "belief_markers: belief of {} in {} skipped: {why}",
                b.object,
                b.room
            );
            continue;
        }
        if !objects.contains(&b.object) {
            objects.push(b.object.clone());
        }
        for ((name, position), &p) in b.locations.iter().zip(&b.positions).zip(&b.probabilities) {
            if !(position.x.is_finite() && position.y.is_finite()) {
                continue;
            }
            places
                .entry((b.room.clone(), name.clone()))
                .or_insert_with(|| Place {
                    position: position.clone(),
                    objects: Vec::new(),
                })
                .objects
                .push((b.object.clone(), p, &b.committed == name));
        }
    }
    let header = std_msgs::Header {
        seq: 0,
        stamp: msg.header.stamp,
        frame_id: if msg.header.frame_id.is_empty() {
            "map".into()
        } else {
            msg.header.frame_id.clone()
        },
    };
    let mut out = vec![visualization_msgs::Marker {
        header: header.clone(),
        action: visualization_msgs::Marker::DELETEALL as i32,
        ..Default::default()
    }];
    let width = 0.2;
    for (id, ((_, name), place)) in places.iter().enumerate() {
        let n = place.objects.len() as f64;
        let mut label = name.clone();
        for (k, (object, p, committed)) in place.objects.iter().enumerate() {
            let colour = colour(objects.iter().position(|o| o == object).unwrap_or(0));
            let height = (p * bar_height).max(0.005);
            out.push(visualization_msgs::Marker {
                header: header.clone(),
                ns: "bars".into(),
                id: (id * 64 + k) as i32,
                type_: visualization_msgs::Marker::CUBE as i32,
                action: visualization_msgs::Marker::ADD as i32,
                pose: at(
                    place.position.x + (k as f64 - (n - 1.0) / 2.0) * 1.5 * width,
                    place.position.y,
                    height / 2.0,
                ),
                scale: geometry_msgs::Vector3 {
                    x: width,
                    y: width,
                    z: height,
                },
                color: colour,
                ..Default::default()
            });
            label.push_str(&format!(
                "\n{object} {p:.2}{}",
                if *committed { " (answer)" } else { "" }
            ));
        }
        out.push(visualization_msgs::Marker {
            header: header.clone(),
            ns: "labels".into(),
            id: id as i32,
            type_: visualization_msgs::Marker::TEXT_VIEW_FACING as i32,
            action: visualization_msgs::Marker::ADD as i32,
            pose: at(place.position.x, place.position.y, bar_height + 0.3),
            scale: geometry_msgs::Vector3 {
                x: 0.0,
                y: 0.0,
                z: 0.2,
            },
            color: std_msgs::ColorRGBA {
                r: 1.0,
                g: 1.0,
                b: 1.0,
                a: 1.0,
            },
            text: label,
            ..Default::default()
        });
    }
    visualization_msgs::MarkerArray { markers: out }
}

/// Why a belief cannot be drawn, if it cannot.
fn check(b: &objsearch_msgs::ObjectBelief) -> Result<(), String> {
    if b.positions.len() != b.locations.len() || b.probabilities.len() != b.locations.len() {
        return Err(format!(
            "{} locations, {} positions and {} probabilities",
            b.locations.len(),
            b.positions.len(),
            b.probabilities.len()
        ));
    }
    if let Some(p) = b
        .probabilities
        .iter()
        .chain([&b.p_none])
        .find(|p| !(0.0..=1.0).contains(*p))
    {
        return Err(format!("probability {p} is not in [0, 1]"));
    }
    Ok(())
}

/// A pose at (x, y, z), unrotated.
fn at(x: f64, y: f64, z: f64) -> geometry_msgs::Pose {
    geometry_msgs::Pose {
        position: geometry_msgs::Point { x, y, z },
        orientation: geometry_msgs::Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        },
    }
}

/// The colour of the k-th object (a fixed, distinguishable palette).
fn colour(k: usize) -> std_msgs::ColorRGBA {
    const PALETTE: [(f32, f32, f32); 6] = [
        (0.12, 0.47, 0.71),
        (0.84, 0.15, 0.16),
        (0.17, 0.63, 0.17),
        (1.0, 0.5, 0.05),
        (0.58, 0.4, 0.74),
        (0.55, 0.34, 0.29),
    ];
    let (r, g, b) = PALETTE[k % PALETTE.len()];
    std_msgs::ColorRGBA { r, g, b, a: 0.9 }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn belief(probabilities: Vec<f64>, p_none: f64) -> objsearch_msgs::ObjectBelief {
        objsearch_msgs::ObjectBelief {
            object: "coke".into(),
            room: "kitchen".into(),
            locations: vec!["table_1".into(), "table_2".into()],
            positions: vec![geometry_msgs::Point::default(); 2],
            probabilities,
            p_none,
            ..Default::default()
        }
    }

    #[test]
    fn beliefs_whose_lists_do_not_line_up_or_whose_probabilities_are_off_are_refused() {
        assert!(check(&belief(vec![0.5, 0.25], 0.25)).is_ok());
        let short = check(&belief(vec![0.5], 0.5)).unwrap_err();
        assert!(
            short.contains("2 locations") && short.contains("1 probabilities"),
            "{short}"
        );
        let nan = check(&belief(vec![f64::NAN, 0.5], 0.5)).unwrap_err();
        assert!(nan.contains("NaN"), "{nan}");
        assert!(check(&belief(vec![0.5, 0.5], -0.1)).is_err());
        assert!(check(&belief(vec![1.5, 0.0], 0.0)).is_err());
    }
}
