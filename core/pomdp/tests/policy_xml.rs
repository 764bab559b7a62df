//! SARSOP policy XML: write/read round trip, sparse vectors, errors with file:line.

use pomdp::{AlphaPolicy, AlphaVector, Belief};

#[test]
fn round_trip() {
    let p = AlphaPolicy {
        n_states: 2,
        vectors: vec![
            AlphaVector {
                action: 0,
                values: vec![19.3711, 19.3711],
            },
            AlphaVector {
                action: 2,
                values: vec![28.4025, -81.5975],
            },
        ],
    };
    let xml = p.to_sarsop_xml("tiger.pomdp");
    assert!(xml.contains("<AlphaVector vectorLength=\"2\" numObsValue=\"1\" numVectors=\"2\">"));
    let q = AlphaPolicy::from_sarsop_xml(&xml, "p.policy").unwrap();
    assert_eq!(p, q);
    assert_eq!(
        q.action(&Belief::from_dense(&[0.99, 0.01]).unwrap()),
        Some(2)
    );
}

#[test]
fn sparse_vectors() {
    let xml = r#"<?xml version="1.0"?>
<Policy version="0.1" type="value">
<AlphaVector vectorLength="3" numObsValue="1" numVectors="1">
<SparseVector action="1" obsValue="0"><Entry>0 1.5</Entry><Entry>2 -2</Entry></SparseVector>
</AlphaVector>
</Policy>"#;
    let p = AlphaPolicy::from_sarsop_xml(xml, "s.policy").unwrap();
    assert_eq!(p.vectors[0].values, vec![1.5, 0.0, -2.0]);
    assert_eq!(p.vectors[0].action, 1);
}

#[test]
fn errors_have_file_and_line() {
    let bad_len = "<Policy>\n<AlphaVector vectorLength=\"3\">\n<Vector action=\"0\">1 2</Vector>\n</AlphaVector>\n</Policy>";
    let e = AlphaPolicy::from_sarsop_xml(bad_len, "x.policy")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("x.policy:3:") && e.contains("expected 3 numbers"),
        "{e}"
    );
    let e = AlphaPolicy::from_sarsop_xml("<Policy>\n<AlphaVector", "y.policy")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("y.policy:"), "{e}");
    let e = AlphaPolicy::from_sarsop_xml(
        "<Policy>\n<AlphaVector vectorLength=\"1\">\n<Vector>1</Vector></AlphaVector></Policy>",
        "z",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("action"), "{e}");
}

#[test]
fn a_corrupt_vector_length_is_an_error_not_an_allocation() {
    // Found by the fuzz test: a mutated vectorLength asked for 80 GB and aborted the process.
    let huge = "<Policy>\n<AlphaVector vectorLength=\"9999999999\">\n<SparseVector action=\"0\"><Entry>0 1</Entry></SparseVector>\n</AlphaVector>\n</Policy>";
    let e = AlphaPolicy::from_sarsop_xml(huge, "h.policy")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("h.policy:3:") && e.contains("exceed"), "{e}");
    // Many vectors of a moderate length add up too.
    let row = "<SparseVector action=\"0\"><Entry>0 1</Entry></SparseVector>\n".repeat(20);
    let many = format!(
        "<Policy>\n<AlphaVector vectorLength=\"10000000\">\n{row}</AlphaVector>\n</Policy>"
    );
    let e = AlphaPolicy::from_sarsop_xml(&many, "m.policy")
        .unwrap_err()
        .to_string();
    assert!(e.contains("14 vectors") && e.contains("exceed"), "{e}");
}
