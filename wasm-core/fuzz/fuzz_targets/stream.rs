//! Bleeding over time: an arbitrary small mesh, options given as the JSON that
//! JavaScript would pass (up to 12 fields picked by name, any number, repeats
//! allowed; non-finite numbers become `null` or an overflowing literal), parsed by `JsOptions::parse` and
//! `.stream()`, then up to 16 operations on a `Bleeding` with arbitrary
//! arguments: dt is NOT clamped (absurd values are the library's to refuse).
#![no_main]

use arbitrary::Arbitrary;
use bloodstream_core::options::JsOptions;
use bloodstream_core::stream::Bleeding;
use fuzz_common::{assert_finite, FuzzMesh, Id, Num, Vec3Num};
use libfuzzer_sys::fuzz_target;

/// JsOptions fields by name, so that a field the library adds or drops changes
/// nothing here: a name it no longer knows is a refusal (deny_unknown_fields).
const NUMBER_FIELDS: [&str; 14] = [
    "c1",
    "c2",
    "drag",
    "maxLength",
    "maxTime",
    "ballRadius",
    "ballSpacing",
    "dropletRadius",
    "contactAngle",
    "detachBond",
    "rate",
    "pulse",
    "heartRate",
    "clotHalfLife",
];
const INTEGER_FIELDS: [&str; 3] = ["maxSteps", "maxBallsPerStep", "maxBalls"];
const CHOICE_FIELDS: [(&str, [&str; 3]); 2] = [
    ("speedModel", ["closed-form", "inertial", "bogus"]),
    ("widthModel", ["thin-film", "fixed", "bogus"]),
];

#[derive(Debug, Arbitrary)]
enum Field {
    Number(u8, Num),
    Integer(u8, u32),
    Choice(u8, u8),
    Gravity([Num; 3]),
    Floor([Num; 3], [Num; 3]),
}

#[derive(Debug, Arbitrary)]
struct Options(Vec<Field>);

fn number(v: f64) -> String {
    if v.is_nan() {
        "null".into()
    } else if v.is_infinite() {
        if v > 0.0 {
            "1e999".into()
        } else {
            "-1e999".into()
        }
    } else {
        format!("{v:?}")
    }
}

fn array(v: &[Num; 3]) -> String {
    let v: Vec<String> = v.iter().map(|n| number(n.0)).collect();
    format!("[{}]", v.join(","))
}

fn pick<T: Copy>(list: &[T], i: u8) -> T {
    list[usize::from(i) % list.len()]
}

impl Options {
    /// At most 12 fields; a name given twice is a refusal too.
    fn json(&self) -> String {
        let fields: Vec<String> = self
            .0
            .iter()
            .take(12)
            .map(|f| match f {
                Field::Number(i, v) => format!("\"{}\":{}", pick(&NUMBER_FIELDS, *i), number(v.0)),
                Field::Integer(i, v) => format!("\"{}\":{v}", pick(&INTEGER_FIELDS, *i)),
                Field::Choice(i, c) => {
                    let (name, values) = pick(&CHOICE_FIELDS, *i);
                    format!("\"{name}\":\"{}\"", pick(&values, *c))
                }
                Field::Gravity(g) => format!("\"gravity\":{}", array(g)),
                Field::Floor(p, n) => {
                    format!(
                        "\"floor\":{{\"point\":{},\"normal\":{}}}",
                        array(p),
                        array(n)
                    )
                }
            })
            .collect();
        format!("{{{}}}", fields.join(","))
    }
}

#[derive(Debug, Arbitrary)]
enum Op {
    AddSource(Vec3Num),
    Step(Num),
    SetGravity(Vec3Num),
    TakeNewBalls(Id),
    Balls(Id),
    Droplet(Id),
    Clear,
}

#[derive(Debug, Arbitrary)]
struct Input {
    mesh: FuzzMesh,
    options: Options,
    ops: Vec<Op>,
}

fuzz_target!(|input: Input| {
    if fuzz_common::verbose() {
        eprintln!("{input:#?}");
    }
    let Some(surface) = input.mesh.surface() else {
        return;
    };
    let json = input.options.json();
    let options = JsOptions::parse(&json).and_then(|o| o.stream());
    if fuzz_common::verbose() {
        eprintln!("surface: {:?}\noptions {json}: {options:?}", surface.info());
    }
    let Ok(options) = options else {
        return;
    };
    let Ok(mut bleeding) = Bleeding::new(options) else {
        return;
    };
    for op in input.ops.iter().take(16) {
        match *op {
            Op::AddSource(at) => {
                let _ = bleeding.add_source(&surface, at.0);
            }
            Op::Step(dt) => {
                let _ = bleeding.step(&surface, dt.0);
            }
            Op::SetGravity(g) => {
                let _ = bleeding.set_gravity(&surface, g.0);
            }
            Op::TakeNewBalls(id) => {
                if let Ok(balls) = bleeding.take_new_balls(id.0) {
                    for b in balls {
                        assert_finite("ball centre", b.centre);
                        assert_finite("ball normal", b.normal);
                    }
                }
            }
            Op::Balls(id) => {
                let _ = bleeding.balls(id.0).map(|b| b.len());
            }
            Op::Droplet(id) => {
                if let Ok(d) = bleeding.droplet(id.0) {
                    assert_finite("droplet position", d.position);
                    assert_finite("droplet velocity", d.velocity);
                    assert!(
                        d.speed.is_finite(),
                        "droplet speed {} is not finite",
                        d.speed
                    );
                }
            }
            Op::Clear => bleeding.clear(),
        }
        if fuzz_common::verbose() {
            let balls: Vec<usize> = (0..bleeding.source_count())
                .map(|id| bleeding.balls(id).map_or(0, <[_]>::len))
                .collect();
            eprintln!("after {op:?}: balls per source {balls:?}");
        }
    }
});
