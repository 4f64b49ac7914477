//! Property test of the sampler providers: in generated worlds, every sample every sampler
//! provider returns satisfies every fact its signature certifies, decided again by the
//! contract providers in a fresh context.

use c3c::builtins::REGISTRY;
use c3c::compile::sampling::Samplers;
use c3c::compile::{Config, ContractContext, Mode, Value};
use c3c::geometry::{Polygon, Pose};
use c3c::model::signature::{ArgType, Slot};
use c3c::model::types::{builtin_id, Builtin};
use c3c::model::world::{Body, Region, Robot, Role, World};
use c3c::syntax::Span;
use proptest::prelude::*;

/// A box: centre, heading, width, height.
type BoxSpec = (f64, f64, f64, f64, f64);

fn body(name: &str, role: Role, z: f64, on: Option<usize>, b: BoxSpec) -> Body {
    let ty = match role {
        Role::Surface => Builtin::Surface,
        Role::Static => Builtin::Static,
        Role::Movable => Builtin::Movable,
    };
    Body {
        name: name.into(),
        role,
        ty: builtin_id(ty),
        z,
        on,
        pose: Pose::new(b.0, b.1, b.2),
        polygon: Polygon::rectangle(b.3, b.4),
        span: Span::default(),
    }
}

/// A ground, a platform on it, static obstacles, movable boxes (one on the platform) and a
/// region on the ground.
fn world(statics: &[BoxSpec], movables: &[BoxSpec], platform: BoxSpec, region: BoxSpec) -> World {
    let mut bodies = vec![
        body(
            "ground",
            Role::Surface,
            0.0,
            None,
            (4.0, 3.0, 0.0, 8.0, 6.0),
        ),
        body("platform", Role::Static, 0.3, Some(0), platform),
    ];
    for (i, s) in statics.iter().enumerate() {
        bodies.push(body(&format!("s{i}"), Role::Static, 0.5, Some(0), *s));
    }
    for (i, m) in movables.iter().enumerate() {
        bodies.push(body(&format!("m{i}"), Role::Movable, 0.3, Some(0), *m));
    }
    // A small box standing on the platform.
    bodies.push(body(
        "top",
        Role::Movable,
        0.5,
        Some(1),
        (platform.0, platform.1, platform.2, 0.3, 0.3),
    ));
    let r = Polygon::rectangle(region.3, region.4);
    World {
        robot: Robot {
            name: "robot".into(),
            radius: 0.25,
            max_jump_height: 0.4,
            max_jump_distance: 0.8,
            pose: Pose::new(0.5, 0.5, 0.0),
            on: 0,
            holding: None,
            span: Span::default(),
        },
        bodies,
        regions: vec![Region {
            name: "goal".into(),
            on: Some(0),
            polygon: r.transformed(&Pose::new(region.0, region.1, region.2)),
            span: Span::default(),
        }],
    }
}

fn config(w: &World) -> Config {
    Config {
        robot: w.robot.pose,
        robot_on: w.robot.on,
        holding: None,
        poses: w.bodies.iter().map(|b| b.pose).collect(),
        on: w.bodies.iter().map(|b| b.on).collect(),
    }
}

/// The values an input of this type can take in `w`.
fn values(w: &World, t: ArgType) -> Vec<Value> {
    let mut out = vec![];
    for b in t {
        match b {
            Builtin::Robot => out.push(Value::Obj(0)),
            Builtin::Body => {
                out.extend((0..w.bodies.len()).map(|i| Value::Obj(w.object_of_body(i))))
            }
            Builtin::Movable => out.extend(
                (0..w.bodies.len())
                    .filter(|i| w.bodies[*i].role == Role::Movable)
                    .map(|i| Value::Obj(w.object_of_body(i))),
            ),
            Builtin::Region => {
                out.extend((0..w.regions.len()).map(|i| Value::Obj(w.object_of_region(i))))
            }
            Builtin::Real => out.extend([Value::Real(0.5), Value::Real(1.0)]),
            _ => {}
        }
    }
    out
}

fn product(choices: &[Vec<Value>]) -> Vec<Vec<Value>> {
    let mut out = vec![vec![]];
    for c in choices {
        out = out
            .into_iter()
            .flat_map(|p: Vec<Value>| {
                c.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push(*v);
                    q
                })
            })
            .collect();
    }
    out
}

/// Draws `n` samples per stream from every sampler provider for every input combination;
/// checks every certified fact on every sample; returns the samples per provider.
fn check_world(w: &World, seed: u64, n: usize) -> Vec<(&'static str, usize)> {
    let cfg = config(w);
    let samplers = Samplers::new(w, REGISTRY, seed);
    let engine_cx = ContractContext::new(w, Mode::Global);
    let fresh = ContractContext::new(w, Mode::Local);
    let mut counts = vec![];
    for provider in REGISTRY.samplers {
        let sig = provider.signature();
        let choices: Vec<Vec<Value>> = sig.inputs.iter().map(|(_, t)| values(w, t)).collect();
        let mut returned = 0;
        for inputs in product(&choices) {
            for sample in samplers.sample(sig.name, *provider, &inputs, &cfg, n, &engine_cx) {
                assert_eq!(sample.len(), sig.outputs.len(), "{}", sig.name);
                returned += 1;
                for fact in sig.certifies {
                    let contract = REGISTRY
                        .contract_for(fact.contract)
                        .expect("certified contract is registered");
                    let args: Vec<Value> = fact
                        .args
                        .iter()
                        .map(|s| match s {
                            Slot::In(i) => inputs[*i],
                            Slot::Out(j) => sample[*j],
                        })
                        .collect();
                    assert!(
                        fresh.check(contract, &args, &cfg),
                        "`{}` sample {sample:?} for {inputs:?} violates `{}`",
                        sig.name,
                        fact.contract.name
                    );
                }
            }
        }
        counts.push((sig.name, returned));
    }
    counts
}

fn box_on_ground() -> impl Strategy<Value = BoxSpec> {
    (
        1.0..7.0f64,
        1.0..5.0f64,
        -3.1..3.1f64,
        0.3..1.5f64,
        0.3..1.5f64,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    #[test]
    fn every_sample_satisfies_what_its_sampler_certifies(
        statics in prop::collection::vec(box_on_ground(), 0..3),
        movables in prop::collection::vec(box_on_ground(), 1..3),
        platform in (2.0..6.0f64, 2.0..4.0f64, -1.0..1.0f64, 1.0..2.0f64, 1.0..2.0f64),
        region in box_on_ground(),
        seed in 0u64..1000,
    ) {
        let w = world(&statics, &movables, platform, region);
        check_world(&w, seed, 6);
    }
}

/// The property is not vacuous: in a plain world every sampler provider returns samples.
#[test]
fn every_sampler_provider_returns_samples() {
    let w = world(
        &[(6.5, 4.5, 0.0, 0.6, 0.6)],
        &[(2.0, 4.5, 0.3, 0.6, 0.6)],
        (4.0, 2.5, 0.0, 1.5, 1.5),
        (1.5, 1.5, 0.0, 1.5, 1.5),
    );
    for (name, returned) in check_world(&w, 7, 8) {
        assert!(returned > 0, "`{name}` returned no sample");
    }
}
