//! `c3c-unknown/1`: unknown obstacles (cylinders) for `c3c run --unknown FILE`, written by
//! `c3c gen hallway`.
//!
//! ```json
//! {"format": "c3c-unknown/1",
//!  "obstacles": [{"x": 13.2, "y": 6.0, "radius": 0.25, "on": "ground"}]}
//! ```
//! Every obstacle is an object with exactly these fields (`on` optional); an obstacle written
//! any other way (an array `[x, y, radius]`, say) is rejected.

use crate::Format;
use schemars::{JsonSchema, Schema, SchemaGenerator};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;

/// The format tag.
pub const FORMAT: &str = "c3c-unknown/1";

/// A `c3c-unknown/1` document.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct UnknownFile {
    /// Always `"c3c-unknown/1"`.
    #[schemars(extend("const" = "c3c-unknown/1"))]
    pub format: String,
    pub obstacles: Vec<UnknownObstacle>,
}

/// One cylinder: its centre, radius (metres) and the body it stands on (by name; absent: the
/// surface the robot starts on).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "serde_json::Map<String, serde_json::Value>")]
pub struct UnknownObstacle {
    pub x: f64,
    pub y: f64,
    pub radius: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub on: Option<String>,
}

/// The fields of an obstacle object; read only from a JSON object (serde's derived
/// `Deserialize` of a struct also takes a sequence of the fields in order, which this format
/// does not allow).
#[derive(Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
struct ObstacleFields {
    x: f64,
    y: f64,
    radius: f64,
    #[serde(default)]
    on: Option<String>,
}

impl TryFrom<serde_json::Map<String, serde_json::Value>> for UnknownObstacle {
    type Error = serde_json::Error;
    fn try_from(m: serde_json::Map<String, serde_json::Value>) -> Result<Self, Self::Error> {
        let f: ObstacleFields = serde_json::from_value(serde_json::Value::Object(m))?;
        Ok(UnknownObstacle {
            x: f.x,
            y: f.y,
            radius: f.radius,
            on: f.on,
        })
    }
}

impl UnknownFile {
    /// A document holding `obstacles`.
    pub fn new(obstacles: Vec<UnknownObstacle>) -> Self {
        UnknownFile {
            format: FORMAT.into(),
            obstacles,
        }
    }

    /// Reads a document: JSON of this shape with the format tag [`FORMAT`].
    pub fn from_json(text: &str) -> Result<Self, String> {
        let f: UnknownFile =
            serde_json::from_str(text).map_err(|e| format!("not a {FORMAT} file: {e}"))?;
        if f.format != FORMAT {
            return Err(format!(
                "the format is `{}`, but c3c reads `{FORMAT}`",
                f.format
            ));
        }
        Ok(f)
    }

    /// The document as pretty-printed JSON.
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(self)
    }
}

impl Format for UnknownFile {
    const FORMAT: &'static str = FORMAT;
}

/// An obstacle's schema is that of the object it is read from.
impl JsonSchema for UnknownObstacle {
    fn schema_name() -> Cow<'static, str> {
        "UnknownObstacle".into()
    }
    fn json_schema(generator: &mut SchemaGenerator) -> Schema {
        ObstacleFields::json_schema(generator)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips() {
        let f = UnknownFile::new(vec![UnknownObstacle {
            x: 1.5,
            y: 2.0,
            radius: 0.25,
            on: Some("ground".into()),
        }]);
        assert_eq!(
            UnknownFile::from_json(&f.to_json().expect("serialises")),
            Ok(f)
        );
    }

    #[test]
    fn an_obstacle_written_as_an_array_is_rejected() {
        let text = r#"{"format": "c3c-unknown/1", "obstacles": [[13.2, 6.0, 0.25]]}"#;
        let e = UnknownFile::from_json(text).unwrap_err();
        assert!(e.contains("not a c3c-unknown/1 file"), "{e}");
        let text = r#"{"format": "c3c-unknown/1", "obstacles": [{"x": 1, "y": 1, "radius": 0.2, "colour": 3}]}"#;
        assert!(UnknownFile::from_json(text).is_err());
        let text = r#"{"format": "c3c-unknown/2", "obstacles": []}"#;
        assert!(UnknownFile::from_json(text)
            .unwrap_err()
            .contains("c3c-unknown/2"));
    }
}
