//! Checks a problem against its domain: the world, the initial state and the goal.

use super::check::{Checker, Scope};
use super::types::{builtin_id, Builtin, Ty, TypeTable};
use super::world::{Body, Region, Robot, Role, World, GRIP_DISTANCE};
use super::*;
use c3c_geometry::{self as geometry, Polygon, PolygonError, Pose};
use c3c_syntax::ast;
use c3c_syntax::diagnostics::{codes, did_you_mean, Diagnostic, Diagnostics, Label};
use std::collections::{HashMap, HashSet};

#[derive(Clone, Debug)]
pub struct InitValue {
    pub var: VarId,
    pub args: Vec<ObjectId>,
    pub value: Term,
    pub span: Span,
}

#[derive(Clone, Debug)]
pub struct Problem {
    pub name: String,
    pub name_span: Span,
    pub domain: String,
    pub world: World,
    /// Objects in the order of [`World::objects`], with their types.
    pub objects: Vec<(String, Ty, Span)>,
    pub init: Vec<InitValue>,
    pub goal: Vec<CondAt>,
}

/// Sides of a circumscribing polygon standing for a disk in the world.
pub const DISK_SIDES: usize = 16;

/// Most vertices of the polygon of a surface, static or movable body (regions: up to
/// `c3c_geometry::polygon::MAX_VERTICES`). A 256-vertex obstacle lints in a few seconds.
pub const MAX_BODY_VERTICES: usize = 256;

/// Largest heading magnitude of a `:pose`, radians (about 159,000 turns): headings are reduced
/// to (-pi, pi] exactly within it (`c3c_geometry::pose::MAX_EXACT_ANGLE`). Larger is an error.
pub const MAX_HEADING: f64 = 1e6;

/// Largest magnitude of a world number (`:z`, `:radius`, jump limits, pose coordinates), the
/// polygon coordinate limit: beyond it the geometric predicates would lose all precision.
pub const MAX_WORLD_NUMBER: f64 = c3c_geometry::polygon::MAX_COORD;

/// A number as a person would write it: `1.5`, `2`, `1e-300`, `1e18` (not 300 digits).
fn num(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-4..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn bad_world(span: Span, message: impl Into<String>, label: impl Into<String>) -> Diagnostic {
    Diagnostic::error(codes::BAD_WORLD, message, Label::new(span, label))
}

struct Entry<'a> {
    e: &'a ast::WorldEntry,
    kind: EntryKind,
}

#[derive(Clone, Copy, PartialEq)]
enum EntryKind {
    Body(Role, usize),
    Robot,
    Region,
}

fn attr<'a>(e: &'a ast::WorldEntry, key: &str) -> Option<&'a ast::Attr> {
    e.attrs.iter().find(|a| &*a.key.name == key)
}

/// Checks a problem against its domain. Returns the problem (if no errors) and every
/// diagnostic.
///
/// The world is checked in passes: each entry's kind and name, then the bodies' attributes
/// (and their support chains), the robot's, the regions'; the geometry only if all of that is
/// valid. The initial state and the goal are checked even if the world has errors.
pub fn check_problem(p: &ast::Problem, domain: &Domain) -> (Option<Problem>, Diagnostics) {
    let mut diags = Diagnostics::default();
    if let Some(d) = domain_mismatch(p, domain) {
        diags.push(d);
        return (None, diags);
    }
    let types = &domain.types;
    // Entries rejected in the first pass: references to them fail quietly, the entry having an
    // error.
    let (entries, rejected) = entry_kinds(p, types, &mut diags);
    let Some(re) = the_robot(p, &entries, &mut diags) else {
        return (None, diags);
    };
    let body_entries: Vec<&Entry> = entries
        .iter()
        .filter(|x| matches!(x.kind, EntryKind::Body(..)))
        .collect();
    let body_names = Names::new(
        body_entries.iter().map(|x| x.e.name.as_str()).collect(),
        &rejected,
    );
    let bodies = check_bodies(&body_entries, &body_names, &mut diags);
    let robot = check_robot(re, &body_names, &bodies, &mut diags);
    let regions = check_regions(&entries, &body_names, &mut diags);
    // The world, if its entries are valid; the geometry is checked only then.
    let world = match robot {
        Some(robot) if !diags.has_errors() => {
            let world = World {
                robot,
                bodies,
                regions,
            };
            check_initial_geometry(&world, &mut diags);
            let holding_span = attr(re, "holding").map_or(re.span, |a| a.span);
            check_holding(&world, holding_span, &mut diags);
            Some(world)
        }
        _ => None,
    };
    let objects = problem_objects(re, &body_entries, &entries);

    let mut ck = Checker::new(
        types,
        &domain.catalogue,
        &domain.variables,
        &domain.contracts,
        &mut diags,
    );
    ck.rejected = rejected;
    let scope = Scope {
        params: &[],
        objects: &objects,
        what: "problem",
    };
    let init = check_init(&mut ck, p, domain, &scope);
    let mut goal = vec![];
    for g in &p.goal {
        if let Some(c) = ck.condition(g, &scope) {
            goal.push(c);
        }
    }
    let Some(world) = world.filter(|_| !diags.has_errors()) else {
        return (None, diags);
    };
    (
        Some(Problem {
            name: p.name.name.to_string(),
            name_span: p.name.span,
            domain: p.domain.name.to_string(),
            world,
            objects,
            init,
            goal,
        }),
        diags,
    )
}

/// A problem written for another domain.
fn domain_mismatch(p: &ast::Problem, domain: &Domain) -> Option<Diagnostic> {
    if *p.domain.name == *domain.name {
        return None;
    }
    Some(
        Diagnostic::error(
            codes::DOMAIN_MISMATCH,
            format!(
                "problem `{}` is written for domain `{}`, but the domain given is `{}`",
                p.name.name, p.domain.name, domain.name
            ),
            Label::new(p.domain.span, format!("expects domain `{}`", p.domain.name)),
        )
        .with_secondary(Label::new(
            domain.name_span,
            format!("this domain is `{}`", domain.name),
        )),
    )
}

/// First pass over the world: each entry's kind and name. Returns the accepted entries and the
/// names of the rejected ones.
fn entry_kinds<'a>(
    p: &'a ast::Problem,
    types: &TypeTable,
    diags: &mut Diagnostics,
) -> (Vec<Entry<'a>>, HashSet<String>) {
    let mut entries: Vec<Entry> = vec![];
    let mut seen: HashMap<&str, Span> = HashMap::new();
    let mut rejected: HashSet<String> = HashSet::new();
    for e in &p.world {
        let kind = match e.kind.as_str() {
            "robot" => EntryKind::Robot,
            "region" => EntryKind::Region,
            k => match types.lookup(k) {
                Some(t) => match types.root(t) {
                    Builtin::Surface => EntryKind::Body(Role::Surface, t),
                    Builtin::Static => EntryKind::Body(Role::Static, t),
                    Builtin::Movable => EntryKind::Body(Role::Movable, t),
                    Builtin::Region => EntryKind::Region,
                    _ => {
                        diags.push(bad_world(
                            e.kind.span,
                            format!("`{k}` is not a kind of world entry"),
                            "expected surface, static, movable, robot, region or a subtype",
                        ));
                        rejected.insert(e.name.name.to_string());
                        continue;
                    }
                },
                None => {
                    let mut cands = vec!["surface", "static", "movable", "robot", "region"];
                    cands.extend(types.names());
                    let mut d = Diagnostic::error(
                        codes::UNKNOWN_NAME,
                        format!("unknown world entry kind `{k}`"),
                        Label::new(e.kind.span, "not a body kind"),
                    );
                    if let Some(s) = did_you_mean(k, cands) {
                        d = d.with_help(format!("did you mean `{s}`?"));
                    } else {
                        d = d.with_help("world entries are `surface`, `static`, `movable`, `robot` or `region` (or a declared subtype)");
                    }
                    diags.push(d);
                    rejected.insert(e.name.name.to_string());
                    continue;
                }
            },
        };
        if let Some(first) = seen.get(e.name.as_str()) {
            diags.push(
                Diagnostic::error(
                    codes::DUPLICATE,
                    format!("`{}` is declared twice in the world", e.name.name),
                    Label::new(e.name.span, "declared again here"),
                )
                .with_secondary(Label::new(*first, "first declared here")),
            );
            continue;
        }
        seen.insert(&e.name.name, e.name.span);
        if &*e.name.name == "none" {
            diags.push(bad_world(
                e.name.span,
                "`none` is reserved and cannot name an object",
                "reserved name",
            ));
            continue;
        }
        entries.push(Entry { e, kind });
    }
    (entries, rejected)
}

/// The one robot of the world.
fn the_robot<'a>(
    p: &ast::Problem,
    entries: &[Entry<'a>],
    diags: &mut Diagnostics,
) -> Option<&'a ast::WorldEntry> {
    let robots: Vec<&Entry> = entries
        .iter()
        .filter(|x| x.kind == EntryKind::Robot)
        .collect();
    if robots.is_empty() {
        diags.push(bad_world(
            p.name.span,
            format!("the world of problem `{}` has no robot", p.name.name),
            "add `(robot NAME :on SUPPORT :pose (x y theta) :radius R ...)` to `:world`",
        ));
        return None;
    }
    if robots.len() > 1 {
        diags.push(
            bad_world(
                robots[1].e.name.span,
                "the world has more than one robot; c3c plans for one",
                "second robot",
            )
            .with_secondary(Label::new(robots[0].e.name.span, "first robot")),
        );
        return None;
    }
    Some(robots[0].e)
}

/// The bodies' attributes, then their support chains, which must end at a surface. Indices are
/// those of `names`, also for bodies with errors.
fn check_bodies(body_entries: &[&Entry], body_names: &Names, diags: &mut Diagnostics) -> Vec<Body> {
    let mut bodies: Vec<Body> = vec![];
    for x in body_entries {
        let EntryKind::Body(role, ty) = x.kind else {
            continue;
        };
        let kind = match role {
            Role::Surface => "surface",
            _ => "static",
        };
        check_attr_keys(x.e, attrs(kind), diags);
        let polygon = shape(x.e, diags).and_then(|p| body_vertices_ok(x.e, p, diags));
        let z = match attr(x.e, "z") {
            Some(a) => number(a, diags),
            None if role == Role::Surface => Some(0.0),
            None => {
                diags.push(bad_world(
                    x.e.name.span,
                    format!("`{}` needs `:z`, the height of its top", x.e.name.name),
                    "missing `:z`",
                ));
                None
            }
        };
        let pose = pose_attr(x.e, diags);
        let on = match (role, attr(x.e, "on")) {
            (Role::Surface, _) => Some(None),
            (_, Some(a)) => support_ref(a, body_names, &x.e.name, diags).map(Some),
            (_, None) => {
                diags.push(bad_world(
                    x.e.name.span,
                    format!("`{}` needs `:on`, the body it stands on", x.e.name.name),
                    "missing `:on`",
                ));
                None
            }
        };
        if let (Some(polygon), Some(z), Some(pose), Some(on)) = (polygon, z, pose, on) {
            bodies.push(Body {
                name: x.e.name.name.to_string(),
                role,
                ty,
                z,
                on,
                pose,
                polygon,
                span: x.e.span,
            });
        } else {
            // Keep indices aligned with `body_names`; the problem is rejected anyway.
            bodies.push(Body {
                name: x.e.name.name.to_string(),
                role,
                ty,
                z: 0.0,
                on: None,
                pose: Pose::identity(),
                polygon: Polygon::rectangle(1.0, 1.0),
                span: x.e.span,
            });
        }
    }
    // Support chains must end at a surface.
    for (i, b) in bodies.iter().enumerate() {
        let mut cur = b.on;
        let mut steps = 0;
        while let Some(s) = cur {
            steps += 1;
            if s == i || steps > bodies.len() {
                diags.push(bad_world(
                    b.span,
                    format!("`{}` stands on itself through a cycle of supports", b.name),
                    "support cycle",
                ));
                break;
            }
            cur = bodies[s].on;
        }
    }

    bodies
}

/// The robot's attributes.
fn check_robot(
    re: &ast::WorldEntry,
    body_names: &Names,
    bodies: &[Body],
    diags: &mut Diagnostics,
) -> Option<Robot> {
    check_attr_keys(re, attrs("robot"), diags);
    let req_num = |key: &str, diags: &mut Diagnostics| match attr(re, key) {
        Some(a) => number(a, diags),
        None => {
            diags.push(bad_world(
                re.name.span,
                format!("robot `{}` needs `:{key}`", re.name.name),
                format!("missing `:{key}`"),
            ));
            None
        }
    };
    let radius = req_num("radius", diags);
    let mjh = req_num("max-jump-height", diags);
    let mjd = req_num("max-jump-distance", diags);
    for (v, key) in [
        (radius, "radius"),
        (mjh, "max-jump-height"),
        (mjd, "max-jump-distance"),
    ] {
        if let Some(v) = v {
            if v < 0.0 || (key == "radius" && v <= 0.0) {
                let a = attr(re, key).map(|a| a.span).unwrap_or(re.name.span);
                diags.push(bad_world(
                    a,
                    format!(
                        "robot `:{key}` must be {}, not {v}",
                        if key == "radius" {
                            "positive"
                        } else {
                            "non-negative"
                        }
                    ),
                    "invalid value",
                ));
            }
        }
    }
    let rpose = pose_attr(re, diags);
    let ron = match attr(re, "on") {
        Some(a) => support_ref(a, body_names, &re.name, diags),
        None => {
            diags.push(bad_world(
                re.name.span,
                format!(
                    "robot `{}` needs `:on`, the body it stands on",
                    re.name.name
                ),
                "missing `:on`",
            ));
            None
        }
    };
    let holding = match attr(re, "holding") {
        Some(ast::Attr {
            value: ast::AttrValue::Name(n),
            ..
        }) if &*n.name == "none" => Some(None),
        Some(a) => match support_ref(a, body_names, &re.name, diags) {
            Some(h) if bodies[h].role == Role::Movable => Some(Some(h)),
            Some(h) => {
                diags.push(bad_world(
                    a.span,
                    format!(
                        "the robot can hold only movable bodies, and `{}` is not movable",
                        bodies[h].name
                    ),
                    "not movable",
                ));
                None
            }
            None => None,
        },
        None => Some(None),
    };

    Some(Robot {
        name: re.name.name.to_string(),
        radius: radius?,
        max_jump_height: mjh?,
        max_jump_distance: mjd?,
        pose: rpose?,
        on: ron?,
        holding: holding?,
        span: re.span,
    })
}

/// The regions' attributes.
fn check_regions(entries: &[Entry], body_names: &Names, diags: &mut Diagnostics) -> Vec<Region> {
    let mut regions = vec![];
    for x in entries.iter().filter(|x| x.kind == EntryKind::Region) {
        check_attr_keys(x.e, attrs("region"), diags);
        let polygon = shape(x.e, diags);
        let pose = pose_attr(x.e, diags);
        let on = match attr(x.e, "on") {
            Some(a) => support_ref(a, body_names, &x.e.name, diags).map(Some),
            None => Some(None),
        };
        if let (Some(poly), Some(pose), Some(on)) = (polygon, pose, on) {
            regions.push(Region {
                name: x.e.name.name.to_string(),
                on,
                polygon: poly.transformed(&pose),
                span: x.e.span,
            });
        }
    }
    regions
}

/// Objects in [`World::objects`] order (the robot, the bodies, the regions), from the entries,
/// so that the initial state and the goal are checked even if the world has errors.
fn problem_objects(
    re: &ast::WorldEntry,
    body_entries: &[&Entry],
    entries: &[Entry],
) -> Vec<(String, Ty, Span)> {
    let mut objects: Vec<(String, Ty, Span)> = vec![(
        re.name.name.to_string(),
        Ty::of(Builtin::Robot),
        re.name.span,
    )];
    for x in body_entries {
        if let EntryKind::Body(_, ty) = x.kind {
            objects.push((x.e.name.name.to_string(), Ty(vec![ty]), x.e.span));
        }
    }
    for x in entries.iter().filter(|x| x.kind == EntryKind::Region) {
        objects.push((
            x.e.name.name.to_string(),
            Ty(vec![builtin_id(Builtin::Region)]),
            x.e.span,
        ));
    }

    objects
}

/// The `:init` values: state variables not bound to the world, indexed by objects, each value
/// of the variable's type.
fn check_init(
    ck: &mut Checker,
    p: &ast::Problem,
    domain: &Domain,
    scope: &Scope,
) -> Vec<InitValue> {
    let mut init = vec![];
    for f in &p.init {
        let before = ck.diags.count();
        let Some((Term::Var(vi, args), _)) = ck.call_term(&f.target, scope) else {
            if ck.diags.count() == before {
                ck.diags.push(Diagnostic::error(
                    codes::BAD_EFFECT,
                    format!(
                        "`{}` is not a state variable: `:init` sets state variables",
                        f.target.name.name
                    ),
                    Label::new(f.target.name.span, "not a state variable"),
                ));
            }
            continue;
        };
        let var = &domain.variables[vi];
        if var.world.is_some() {
            ck.diags.push(
                Diagnostic::error(codes::BAD_WORLD, format!("`{}` is given by the world, not by `:init`", var.name), Label::new(f.span, "set by the world entries"))
                    .with_help("set poses, supports and what the robot holds with `:pose`, `:on` and `:holding` in `:world`"),
            );
            continue;
        }
        let Some((value, vty)) = ck.term(&f.value, scope) else {
            continue;
        };
        if !ck.types.ty_within(&vty, &var.value) {
            ck.diags.push(
                Diagnostic::error(
                    codes::TYPE_MISMATCH,
                    format!(
                        "`{}` holds {}, but this value is {}",
                        var.name,
                        ck.types.display(&var.value),
                        ck.types.display(&vty)
                    ),
                    Label::new(
                        f.value.span(),
                        format!("this is {}", ck.types.display(&vty)),
                    ),
                )
                .with_secondary(Label::new(
                    var.span,
                    format!("`{}` is declared here", var.name),
                )),
            );
            continue;
        }
        let objs: Vec<ObjectId> = args
            .iter()
            .filter_map(|a| {
                if let Term::Object(o) = a {
                    Some(*o)
                } else {
                    None
                }
            })
            .collect();
        if objs.len() != args.len() {
            ck.diags.push(Diagnostic::error(
                codes::TYPE_MISMATCH,
                "state variables in `:init` are indexed by object names",
                Label::new(f.target.span, "expected object names"),
            ));
            continue;
        }
        init.push(InitValue {
            var: vi,
            args: objs,
            value,
            span: f.span,
        });
    }
    init
}

/// The attributes of a built-in kind of entry (the syntax layer's one table).
fn attrs(kind: &str) -> &'static [&'static str] {
    c3c_syntax::reader::attributes_of(kind).unwrap_or(&[])
}

fn check_attr_keys(e: &ast::WorldEntry, allowed: &[&str], diags: &mut Diagnostics) {
    let shapes = ["polygon", "box", "disk"];
    let mut shape_seen: Option<Span> = None;
    for (i, a) in e.attrs.iter().enumerate() {
        if !allowed.contains(&a.key.as_str()) {
            let mut d = Diagnostic::error(
                codes::UNKNOWN_KEYWORD,
                format!("`{}` does not take `:{}`", e.kind.name, a.key.name),
                Label::new(a.key.span, "unknown attribute"),
            );
            d = match did_you_mean(&a.key.name, allowed.iter().copied()) {
                Some(s) => d.with_help(format!("did you mean `:{s}`?")),
                None => d.with_help(format!(
                    "`{}` takes {}",
                    e.kind.name,
                    allowed
                        .iter()
                        .map(|k| format!("`:{k}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )),
            };
            diags.push(d);
        }
        if e.attrs[..i].iter().any(|b| b.key.name == a.key.name) {
            diags.push(Diagnostic::error(
                codes::DUPLICATE,
                format!("`:{}` is given twice for `{}`", a.key.name, e.name.name),
                Label::new(a.key.span, "given again here"),
            ));
        }
        if shapes.contains(&a.key.as_str()) {
            if let Some(first) = shape_seen {
                diags.push(
                    Diagnostic::error(
                        codes::DUPLICATE,
                        format!("`{}` has more than one shape", e.name.name),
                        Label::new(a.key.span, "second shape"),
                    )
                    .with_secondary(Label::new(first, "first shape")),
                );
            }
            shape_seen = Some(a.key.span);
        }
    }
}

fn number(a: &ast::Attr, diags: &mut Diagnostics) -> Option<f64> {
    match &a.value {
        ast::AttrValue::Number(n) if n.abs() > MAX_WORLD_NUMBER => {
            diags.push(bad_world(
                a.span,
                format!(
                    "`:{}` is {}: world numbers are at most {} in magnitude",
                    a.key.name,
                    num(*n),
                    num(MAX_WORLD_NUMBER)
                ),
                "out of range",
            ));
            None
        }
        ast::AttrValue::Number(n) => Some(*n),
        _ => {
            diags.push(Diagnostic::error(
                codes::TYPE_MISMATCH,
                format!("`:{}` takes a number", a.key.name),
                Label::new(a.span, "expected a number"),
            ));
            None
        }
    }
}

fn pose_attr(e: &ast::WorldEntry, diags: &mut Diagnostics) -> Option<Pose> {
    match attr(e, "pose") {
        None => Some(Pose::identity()),
        Some(
            a @ ast::Attr {
                value: ast::AttrValue::Pose(p),
                ..
            },
        ) => {
            if p[0].abs() > MAX_WORLD_NUMBER || p[1].abs() > MAX_WORLD_NUMBER {
                diags.push(bad_world(
                    a.span,
                    format!(
                        "the position ({} {}) of `{}` is out of range: coordinates are at most {} in magnitude",
                        num(p[0]), num(p[1]), e.name.name, num(MAX_WORLD_NUMBER)
                    ),
                    "out of range",
                ));
                return None;
            }
            if p[2].abs() > MAX_HEADING {
                diags.push(bad_world(
                    a.span,
                    format!(
                        "the heading {} of `{}` is out of range: headings are radians, at most {} in magnitude",
                        num(p[2]), e.name.name, num(MAX_HEADING)
                    ),
                    "heading out of range",
                ));
                return None;
            }
            // Headings are radians: one beyond a full turn was almost surely meant in degrees.
            if p[2].abs() > std::f64::consts::TAU + 1e-9 {
                diags.push(
                    Diagnostic::warning(
                        codes::BAD_WORLD,
                        format!(
                            "the heading {} of `{}` looks like degrees: headings are radians",
                            p[2], e.name.name
                        ),
                        Label::new(a.span, "more than a full turn"),
                    )
                    .with_help(format!(
                        "{}° is {:.4} (radians); write `:pose ({} {} {:.4})`",
                        p[2],
                        p[2].to_radians(),
                        p[0],
                        p[1],
                        p[2].to_radians()
                    )),
                );
            }
            Some(Pose::new(p[0], p[1], p[2]))
        }
        Some(a) => {
            diags.push(Diagnostic::error(
                codes::TYPE_MISMATCH,
                "`:pose` takes `(x y theta)`",
                Label::new(a.span, "expected `(x y theta)`"),
            ));
            None
        }
    }
}

/// The bodies of the world by name, for `:on` and `:holding`.
struct Names<'a> {
    list: Vec<&'a str>,
    index: HashMap<&'a str, usize>,
    /// Entries rejected earlier: a reference to one is not reported again.
    rejected: &'a HashSet<String>,
}

impl<'a> Names<'a> {
    fn new(list: Vec<&'a str>, rejected: &'a HashSet<String>) -> Names<'a> {
        let mut index = HashMap::new();
        for (i, n) in list.iter().enumerate() {
            index.entry(*n).or_insert(i);
        }
        Names {
            list,
            index,
            rejected,
        }
    }
}

fn support_ref(
    a: &ast::Attr,
    names: &Names,
    owner: &ast::Ident,
    diags: &mut Diagnostics,
) -> Option<usize> {
    let ast::AttrValue::Name(n) = &a.value else {
        diags.push(Diagnostic::error(
            codes::TYPE_MISMATCH,
            format!("`:{}` takes the name of a body", a.key.name),
            Label::new(a.span, "expected a name"),
        ));
        return None;
    };
    if n.name == owner.name {
        diags.push(bad_world(
            n.span,
            format!("`{}` cannot stand on or hold itself", owner.name),
            "refers to itself",
        ));
        return None;
    }
    match names.index.get(n.as_str()) {
        Some(i) => Some(*i),
        None if names.rejected.contains(&*n.name) => None,
        None => {
            let mut d = Diagnostic::error(
                codes::UNKNOWN_NAME,
                format!("unknown body `{}`", n.name),
                Label::new(n.span, "no body of this name in the world"),
            );
            if let Some(s) = did_you_mean(&n.name, names.list.iter().copied()) {
                d = d.with_help(format!("did you mean `{s}`?"));
            }
            diags.push(d);
            None
        }
    }
}

/// A body's polygon (surface, static or movable) with at most [`MAX_BODY_VERTICES`] vertices,
/// or an error: every body enters the freespace (offsets, boolean operations, decompositions),
/// whose cost grows faster than linearly with the vertices. Regions are only point-located
/// and take up to `c3c_geometry::polygon::MAX_VERTICES`.
fn body_vertices_ok(e: &ast::WorldEntry, p: Polygon, diags: &mut Diagnostics) -> Option<Polygon> {
    if p.points.len() <= MAX_BODY_VERTICES {
        return Some(p);
    }
    let span = e
        .attrs
        .iter()
        .find(|a| matches!(a.value, ast::AttrValue::Shape(_)))
        .map_or(e.name.span, |a| a.span);
    diags.push(
        bad_world(
            span,
            format!(
                "`{}` has {} vertices: the polygon of a surface, static or movable body has at most {MAX_BODY_VERTICES}",
                e.name.name,
                p.points.len()
            ),
            "too many vertices",
        )
        .with_help(
            "the freespace the contracts compute grows faster than linearly with the vertices of the bodies: simplify the outline (a polygon that contains it is conservative) or split it into several bodies",
        ),
    );
    None
}

fn shape(e: &ast::WorldEntry, diags: &mut Diagnostics) -> Option<Polygon> {
    let a = e
        .attrs
        .iter()
        .find(|a| matches!(a.value, ast::AttrValue::Shape(_)));
    let Some(a) = a else {
        diags.push(bad_world(
            e.name.span,
            format!("`{}` has no shape", e.name.name),
            "add `:polygon ((x y) ...)`, `:box (w h)` or `:disk r`",
        ));
        return None;
    };
    let ast::AttrValue::Shape(s) = &a.value else {
        return None;
    };
    match s {
        ast::Shape::Box { width, height } => {
            // A box is the rectangle it stands for, validated like a written polygon (a box
            // too thin to enclose area is as degenerate as the polygon of the same corners).
            let valid = if *width > 0.0 && *height > 0.0 {
                Polygon::new(Polygon::rectangle(*width, *height).points).map_err(|e| match e {
                    PolygonError::OutOfRange { .. } => format!(
                        "a side is longer than {} (coordinates are at most {})",
                        num(2.0 * geometry::polygon::MAX_COORD),
                        num(geometry::polygon::MAX_COORD)
                    ),
                    _ => format!(
                        "it encloses an area of {}, below the smallest polygon area {}",
                        num(width * height),
                        num(geometry::polygon::MIN_AREA)
                    ),
                })
            } else {
                Err("its width and height must be positive".to_string())
            };
            match valid {
                Ok(p) => Some(p),
                Err(why) => {
                    diags.push(Diagnostic::error(
                        codes::DEGENERATE_POLYGON,
                        format!("`:box ({} {})` is not a valid rectangle: {why}", num(*width), num(*height)),
                        Label::new(a.span, "degenerate box"),
                    ).with_help(format!(
                        "a box is validated like the polygon of its corners: an area of at least {} and corners within {} of the origin",
                        num(geometry::polygon::MIN_AREA),
                        num(geometry::polygon::MAX_COORD)
                    )));
                    None
                }
            }
        }
        ast::Shape::Disk { radius } => {
            // Conservative: the polygon circumscribes the disk; validated like a polygon.
            let valid = if *radius > 0.0 && radius.is_finite() {
                Polygon::new(Polygon::circumscribing_disk([0.0, 0.0], *radius, DISK_SIDES).points)
                    .map_err(|e| match e {
                        PolygonError::OutOfRange { .. } => format!(
                            "it is larger than the coordinate limit {}",
                            num(geometry::polygon::MAX_COORD)
                        ),
                        _ => format!(
                            "its circumscribing {DISK_SIDES}-gon encloses less than the smallest polygon area {}",
                            num(geometry::polygon::MIN_AREA)
                        ),
                    })
            } else {
                Err("its radius must be positive".to_string())
            };
            match valid {
                Ok(p) => Some(p),
                Err(why) => {
                    diags.push(Diagnostic::error(
                        codes::DEGENERATE_POLYGON,
                        format!("`:disk {}` is not a valid disk: {why}", num(*radius)),
                        Label::new(a.span, "degenerate disk"),
                    ).with_help(format!(
                        "a disk stands for its circumscribing {DISK_SIDES}-gon, validated like a polygon: an area of at least {} and corners within {} of the origin",
                        num(geometry::polygon::MIN_AREA),
                        num(geometry::polygon::MAX_COORD)
                    )));
                    None
                }
            }
        }
        ast::Shape::Polygon(points) => {
            let pts: Vec<[f64; 2]> = points.iter().map(|(p, _)| *p).collect();
            let span_of = |i: usize| points.get(i).map(|(_, s)| *s).unwrap_or(a.span);
            match Polygon::new(pts) {
                Ok(p) => Some(p),
                Err(err) => {
                    // Vertices and edges are numbered from 1 in messages, in the order written.
                    let (code, what, label_span, label) = match &err {
                        PolygonError::SelfIntersecting { edge_a, edge_b } => (
                            codes::SELF_INTERSECTING,
                            format!("edges {} and {} cross or touch", edge_a + 1, edge_b + 1),
                            span_of(*edge_b),
                            format!("edge {} starts here and crosses edge {}", edge_b + 1, edge_a + 1),
                        ),
                        PolygonError::RepeatedVertex { first, second } => (
                            codes::DEGENERATE_POLYGON,
                            format!("vertices {} and {} coincide", first + 1, second + 1),
                            span_of(*second),
                            format!("vertex {} repeats vertex {}", second + 1, first + 1),
                        ),
                        PolygonError::NonFinite { index } => (
                            codes::DEGENERATE_POLYGON,
                            format!("vertex {} is not a finite point", index + 1),
                            span_of(*index),
                            "not a finite point".to_string(),
                        ),
                        PolygonError::OutOfRange { index } => (
                            codes::DEGENERATE_POLYGON,
                            format!("vertex {} is too far from the origin (coordinates are at most 1e9)", index + 1),
                            span_of(*index),
                            "too far out".to_string(),
                        ),
                        PolygonError::TooFewVertices { count } => (
                            codes::DEGENERATE_POLYGON,
                            format!("a polygon needs at least 3 distinct vertices, this one has {count}"),
                            a.span,
                            "too few vertices".to_string(),
                        ),
                        PolygonError::ZeroArea { .. } => (
                            codes::DEGENERATE_POLYGON,
                            "it encloses no area (are its vertices on one line?)".to_string(),
                            a.span,
                            "no area".to_string(),
                        ),
                        #[allow(unreachable_patterns)]
                        _ => (
                            codes::DEGENERATE_POLYGON,
                            err.to_string(),
                            a.span,
                            "this polygon".to_string(),
                        ),
                    };
                    let mut d = Diagnostic::error(
                        code,
                        format!("invalid polygon for `{}`: {what}", e.name.name),
                        Label::new(label_span, label),
                    );
                    match err {
                        PolygonError::SelfIntersecting { edge_a, .. } => {
                            d = d
                                .with_secondary(Label::new(
                                    span_of(edge_a),
                                    format!("edge {} starts here", edge_a + 1),
                                ))
                                .with_help("list the vertices in order around the boundary");
                        }
                        PolygonError::RepeatedVertex { first, .. } => {
                            d = d.with_secondary(Label::new(
                                span_of(first),
                                format!("vertex {} is here", first + 1),
                            ));
                        }
                        _ => {}
                    }
                    diags.push(d);
                    None
                }
            }
        }
    }
}

/// How far beyond [`GRIP_DISTANCE`] the gap to a body held at the start may be: the rounding
/// of poses written with a few decimals (the `touching` contract's own tolerance below contact).
pub const HOLD_TOL: f64 = geometry::TOUCH_TOL;

/// A body the robot holds at the start is on the robot's support and within grip distance of
/// its disk, decided as the `touching` contract decides grasping: the gap between the disk and
/// the body's footprint is between `−TOUCH_TOL` and [`GRIP_DISTANCE`] (plus [`HOLD_TOL`]).
/// (An overlap deeper than that is already reported as a collision.) The error is at the
/// `:holding` attribute.
fn check_holding(w: &World, holding_span: Span, diags: &mut Diagnostics) {
    let r = &w.robot;
    let Some(h) = r.holding else { return };
    let b = &w.bodies[h];
    if b.on != Some(r.on) {
        let on =
            b.on.map_or("nothing".to_string(), |s| format!("`{}`", w.bodies[s].name));
        diags.push(
            Diagnostic::error(
                codes::HELD_OUT_OF_REACH,
                format!(
                    "robot `{}` starts holding `{}`, which stands on {on}, not on the robot's support `{}`",
                    r.name, b.name, w.bodies[r.on].name
                ),
                Label::new(holding_span, "held here"),
            )
            .with_secondary(Label::new(b.span, format!("`{}` is here", b.name)))
            .with_help("hold a body on the robot's support, within grip distance of its disk, or start with `:holding none`"),
        );
        return;
    }
    let gap = w.grip_gap(h, r.pose.xy());
    if gap > GRIP_DISTANCE + HOLD_TOL {
        diags.push(
            Diagnostic::error(
                codes::HELD_OUT_OF_REACH,
                format!(
                    "robot `{}` starts holding `{}`, but its disk is {gap:.3} m from it (a held body must be within the grip distance, {GRIP_DISTANCE} m)",
                    r.name, b.name
                ),
                Label::new(holding_span, format!("`{}` is out of reach", b.name)),
            )
            .with_secondary(Label::new(b.span, format!("`{}` is here", b.name)))
            .with_help(format!(
                "place the robot so that its disk touches `{}` (a gap of at most {GRIP_DISTANCE} m), or start with `:holding none`",
                b.name
            )),
        );
    }
}

/// Every body inside its support and clear of the other bodies on it; the robot likewise.
fn check_initial_geometry(w: &World, diags: &mut Diagnostics) {
    let world_poly: Vec<Polygon> = w
        .bodies
        .iter()
        .map(|b| b.polygon.transformed(&b.pose))
        .collect();
    // Bodies on the same support that may overlap: those whose boxes meet (an overlap needs
    // the boxes to overlap by more than the tolerance), found by a sweep rather than over all
    // pairs; reported in the order of the pairs, as a test of every pair would.
    let boxes: Vec<_> = world_poly
        .iter()
        .zip(&w.bodies)
        .map(|(p, b)| match b.on {
            Some(_) => p.bounding_box(),
            None => ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        })
        .collect();
    let mut near: Vec<Vec<usize>> = vec![vec![]; w.bodies.len()];
    for (i, j) in geometry::meeting_boxes(&boxes) {
        if w.bodies[i].on.is_some() && w.bodies[i].on == w.bodies[j].on {
            near[i].push(j);
        }
    }
    for (i, b) in w.bodies.iter().enumerate() {
        let Some(s) = b.on else { continue };
        if !geometry::polygon_inside_polygon(&world_poly[i], &world_poly[s]) {
            diags.push(
                Diagnostic::error(
                    codes::OFF_SUPPORT,
                    format!(
                        "`{}` is not inside its support `{}` at the start",
                        b.name, w.bodies[s].name
                    ),
                    Label::new(b.span, "this body"),
                )
                .with_secondary(Label::new(w.bodies[s].span, "its support")),
            );
        }
        if b.z < w.bodies[s].z {
            diags.push(Diagnostic::warning(
                codes::BAD_WORLD,
                format!(
                    "the top of `{}` (z = {}) is below the top of its support `{}` (z = {})",
                    b.name, b.z, w.bodies[s].name, w.bodies[s].z
                ),
                Label::new(b.span, "this body"),
            ));
        }
        for &j in &near[i] {
            let o = &w.bodies[j];
            if geometry::polygons_overlap(&world_poly[i], &world_poly[j]) {
                diags.push(
                    Diagnostic::error(
                        codes::COLLISION,
                        format!("`{}` and `{}` overlap at the start", b.name, o.name),
                        Label::new(o.span, format!("overlaps `{}`", b.name)),
                    )
                    .with_secondary(Label::new(b.span, format!("`{}` is here", b.name))),
                );
            }
        }
    }
    let r = &w.robot;
    let c = r.pose.xy();
    if !geometry::disk_inside_polygon(c, r.radius, &world_poly[r.on]) {
        diags.push(
            Diagnostic::error(
                codes::OFF_SUPPORT,
                format!(
                    "robot `{}` (radius {}) is not inside its support `{}` at the start",
                    r.name, r.radius, w.bodies[r.on].name
                ),
                Label::new(r.span, "the robot"),
            )
            .with_secondary(Label::new(w.bodies[r.on].span, "its support")),
        );
    }
    for (j, o) in w.bodies.iter().enumerate() {
        if o.on == Some(r.on) && !geometry::disk_clear_of_polygon(c, r.radius, &world_poly[j]) {
            diags.push(
                Diagnostic::error(
                    codes::COLLISION,
                    format!("robot `{}` overlaps `{}` at the start", r.name, o.name),
                    Label::new(r.span, format!("overlaps `{}`", o.name)),
                )
                .with_secondary(Label::new(o.span, format!("`{}` is here", o.name))),
            );
        }
    }
}
