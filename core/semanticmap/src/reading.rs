//! One detector reading checked item by item before it becomes evidence: every name it searched for and every
//! detection it reports is resolved against the map (an instance, or a class standing for its instances), a bad
//! item is refused by name and the good ones are kept. A detection that cannot be used leaves its object out of
//! the reading altogether (recording it "not seen" would be evidence the detector never gave).

use problog::program::{Goal, Program};

use crate::kb::{atom_name, KnowledgeBase};
use crate::room::RoomModel;
use crate::Error;

/// The class of every movable object of a map: `(instance, class)`, e.g. `("coke", "sodacan")`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ObjectClasses(Vec<(String, String)>);

impl ObjectClasses {
    /// The classes of the knowledge base's program: for every clause `movable_object(X) :- C(X).`, the
    /// instances `C` holds for (maps/objects.pl: `movable_object(X) :- sodacan(X).` with `sodacan(coke).`).
    pub fn of(kb: &KnowledgeBase) -> Result<ObjectClasses, Error> {
        let program = Program::from_source(kb.program())?;
        let mut classes = Vec::new();
        for clause in &program.clauses {
            let [head] = clause.heads.as_slice() else {
                continue;
            };
            let is_movable = head
                .atom
                .functor()
                .is_some_and(|(f, n)| f.as_str() == "movable_object" && n == 1);
            if !is_movable || head.prob.is_some() {
                continue;
            }
            if let Goal::Call { term, .. } = &clause.body {
                if let Some((class, 1)) = term.functor() {
                    classes.push(class.as_str().to_string());
                }
            }
        }
        let mut pairs = Vec::new();
        for class in classes {
            for args in kb.facts(&format!("{class}(X)"))? {
                if let Some(instance) = args.first().and_then(atom_name) {
                    pairs.push((instance.to_string(), class.clone()));
                }
            }
        }
        Ok(ObjectClasses(pairs))
    }

    /// The class of `object`, if the map knows it.
    pub fn class_of(&self, object: &str) -> Option<&str> {
        self.0
            .iter()
            .find(|(o, _)| o == object)
            .map(|(_, c)| c.as_str())
    }

    /// The instances of `class` among `objects`, in the order of `objects`.
    pub fn instances<'o>(&self, class: &str, objects: &'o [String]) -> Vec<&'o String> {
        objects
            .iter()
            .filter(|o| self.class_of(o) == Some(class))
            .collect()
    }
}

/// One detection of a reading, as the detector named it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sighting {
    /// The object's class, e.g. "sodacan" (may be empty when the instance is given).
    pub class: String,
    /// The object's instance name, e.g. "coke"; empty when the detector only knows the class.
    pub instance: String,
    /// Why the detection itself is unusable (e.g. a confidence outside [0, 1]), if it is.
    pub defect: Option<String>,
}

/// A reading after checking: what becomes evidence and what was refused.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Resolved {
    /// `(object, seen)` for every object the reading says something about, searched ones first.
    pub results: Vec<(String, bool)>,
    /// One line per refused item, naming it and why.
    pub refused: Vec<String>,
}

/// Checks one reading taken in `room` item by item: `searched` names instances or classes (a class stands for
/// all its instances in the room), `sightings` are the detections. A detection by class only resolves to the
/// room's one instance of that class, and is refused as ambiguous when there are several (those instances are
/// then left out). A detection of an object not searched for still counts as seen.
pub fn resolve(
    room: &RoomModel,
    classes: &ObjectClasses,
    searched: &[String],
    sightings: &[Sighting],
) -> Resolved {
    let known: Vec<String> = room.objects.iter().map(|o| o.name.clone()).collect();
    let mut refused = Vec::new();
    let mut looked: Vec<String> = Vec::new();
    for s in searched {
        if known.contains(s) {
            push_unique(&mut looked, s);
            continue;
        }
        let instances = classes.instances(s, &known);
        if instances.is_empty() {
            refused.push(format!(
                "searched {s:?}: neither an object nor a class of object the map looks for in {}",
                room.name
            ));
        }
        for o in instances {
            push_unique(&mut looked, o);
        }
    }
    let mut seen: Vec<String> = Vec::new();
    let mut undecided: Vec<String> = Vec::new();
    for d in sightings {
        let targets: Vec<String> = if !d.instance.is_empty() {
            if !known.contains(&d.instance) {
                refused.push(format!(
                    "detection of {:?}: not an object the map looks for in {}",
                    d.instance, room.name
                ));
                continue;
            }
            match classes.class_of(&d.instance) {
                Some(c) if !d.class.is_empty() && c != d.class => {
                    refused.push(format!(
                        "detection of {} as a {:?}: the map has it as a {c}",
                        d.instance, d.class
                    ));
                    push_unique(&mut undecided, &d.instance);
                    continue;
                }
                _ => vec![d.instance.clone()],
            }
        } else {
            let instances = classes.instances(&d.class, &known);
            match instances.as_slice() {
                [] => {
                    refused.push(format!(
                        "detection of class {:?} without instance_id: the map has no object of that class in {}",
                        d.class, room.name
                    ));
                    continue;
                }
                [one] => vec![(*one).clone()],
                several => {
                    let names: Vec<&str> = several.iter().map(|s| s.as_str()).collect();
                    refused.push(format!(
                        "detection of class {:?} without instance_id is ambiguous: the map has {}",
                        d.class,
                        names.join(", ")
                    ));
                    for o in several {
                        push_unique(&mut undecided, o);
                    }
                    continue;
                }
            }
        };
        if let Some(why) = &d.defect {
            refused.push(format!("detection of {}: {why}", targets.join(", ")));
            for o in &targets {
                push_unique(&mut undecided, o);
            }
            continue;
        }
        for o in &targets {
            push_unique(&mut seen, o);
        }
    }
    for o in seen.clone() {
        push_unique(&mut looked, &o);
    }
    let results = looked
        .into_iter()
        .filter(|o| !undecided.contains(o))
        .map(|o| {
            let s = seen.contains(&o);
            (o, s)
        })
        .collect();
    Resolved { results, refused }
}

/// Appends `o` to `list` unless it is there already.
fn push_unique(list: &mut Vec<String>, o: &str) {
    if !list.iter().any(|x| x == o) {
        list.push(o.to_string());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn kitchen() -> (RoomModel, ObjectClasses) {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../maps/kitchen.pl");
        let kb = KnowledgeBase::from_map_file(&path).unwrap();
        let room = RoomModel::all_from_kb(&kb).unwrap().remove(0);
        (room, ObjectClasses::of(&kb).unwrap())
    }

    fn names(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| s.to_string()).collect()
    }

    fn sighting(class: &str, instance: &str) -> Sighting {
        Sighting {
            class: class.into(),
            instance: instance.into(),
            defect: None,
        }
    }

    #[test]
    fn the_classes_come_from_the_map() {
        let (_, classes) = kitchen();
        assert_eq!(classes.class_of("coke"), Some("sodacan"));
        assert_eq!(classes.class_of("cereal"), Some("cereal_box"));
        assert_eq!(classes.class_of("table_1"), None);
    }

    #[test]
    fn one_unknown_name_refuses_that_item_only() {
        let (room, classes) = kitchen();
        let r = resolve(
            &room,
            &classes,
            &names(&["coke", "spoon", "cereal"]),
            &[sighting("", "coke"), sighting("", "fork")],
        );
        assert_eq!(
            r.results,
            vec![("coke".to_string(), true), ("cereal".to_string(), false)]
        );
        assert_eq!(r.refused.len(), 2, "{:?}", r.refused);
        assert!(r.refused[0].contains("\"spoon\""), "{:?}", r.refused);
        assert!(r.refused[1].contains("\"fork\""), "{:?}", r.refused);
    }

    #[test]
    fn a_class_only_detection_names_the_rooms_instance_of_that_class() {
        let (room, classes) = kitchen();
        let r = resolve(
            &room,
            &classes,
            &names(&["sodacan", "cereal"]),
            &[sighting("sodacan", "")],
        );
        assert_eq!(
            r.results,
            vec![("coke".to_string(), true), ("cereal".to_string(), false)]
        );
        assert!(r.refused.is_empty(), "{:?}", r.refused);
    }

    #[test]
    fn an_ambiguous_class_only_detection_is_refused_and_its_objects_left_out() {
        let (mut room, _) = kitchen();
        let classes = ObjectClasses(vec![
            ("coke".into(), "sodacan".into()),
            ("cereal".into(), "sodacan".into()),
        ]);
        let r = resolve(
            &room,
            &classes,
            &names(&["coke", "cereal"]),
            &[sighting("sodacan", "")],
        );
        assert!(r.results.is_empty(), "{:?}", r.results);
        assert!(r.refused[0].contains("ambiguous"), "{:?}", r.refused);
        room.objects.retain(|o| o.name == "coke");
        let r = resolve(
            &room,
            &classes,
            &names(&["coke"]),
            &[sighting("sodacan", "")],
        );
        assert_eq!(r.results, vec![("coke".to_string(), true)]);
    }

    #[test]
    fn a_defective_or_mislabelled_detection_leaves_its_object_out() {
        let (room, classes) = kitchen();
        let bad = Sighting {
            defect: Some("confidence NaN is not in [0, 1]".into()),
            ..sighting("sodacan", "coke")
        };
        let r = resolve(&room, &classes, &names(&["coke", "cereal"]), &[bad]);
        assert_eq!(r.results, vec![("cereal".to_string(), false)]);
        assert!(r.refused[0].contains("confidence NaN"), "{:?}", r.refused);
        let r = resolve(
            &room,
            &classes,
            &names(&["coke", "cereal"]),
            &[sighting("cereal_box", "coke")],
        );
        assert_eq!(r.results, vec![("cereal".to_string(), false)]);
        assert!(
            r.refused[0].contains("as a \"cereal_box\""),
            "{:?}",
            r.refused
        );
    }
}
