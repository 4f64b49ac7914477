//! The oracle must stay independent of the code it checks: its only dependencies are geo and
//! serde_json, never the c3c crate (nor any other crate of the workspace).

#[test]
fn depends_on_geo_and_serde_json_only() {
    let manifest = include_str!("../Cargo.toml");
    let mut section = "";
    let mut deps = Vec::new();
    for line in manifest.lines().map(str::trim) {
        if line.starts_with('[') {
            section = line;
        } else if section.ends_with("dependencies]") && !line.is_empty() && !line.starts_with('#') {
            let name = line.split(['=', '.', ' ']).next().unwrap_or(line);
            deps.push((section.to_string(), name.to_string()));
        }
    }
    let names: Vec<&str> = deps.iter().map(|(_, n)| n.as_str()).collect();
    assert_eq!(names, ["geo", "serde_json"], "{deps:?}");
    assert!(deps.iter().all(|(s, _)| s == "[dependencies]"), "{deps:?}");
}
