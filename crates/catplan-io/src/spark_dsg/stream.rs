//! Walking a Spark-DSG JSON document as a stream (serde's visitors over a reader): the
//! top-level fields one by one, and the `nodes` and `edges` arrays one record at a time, so
//! no tree of the whole document and no copy of its text is ever held. Each record goes to
//! the [`Sink`] as soon as it is read.

use super::locate::Step;
use super::DsgError;
use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Value as Json};
use std::fmt;

/// What the walk hands its records to.
pub(super) trait Sink {
    /// One node record, the `index`-th of `nodes`.
    fn node(&mut self, index: usize, record: Map<String, Json>) -> Result<(), DsgError>;
    /// One edge record, the `index`-th of `edges`.
    fn edge(&mut self, index: usize, record: Map<String, Json>) -> Result<(), DsgError>;
    /// A top-level field other than `nodes` and `edges`, in file order.
    fn top_field(&mut self, name: String, value: Json) -> Result<(), DsgError>;
}

/// Walks the document `d` into `sink`. An error is the sink's, or serde_json's (syntax,
/// truncation) with its line and column.
pub(super) fn walk<'de, D, S>(d: D, sink: &mut S) -> Result<(), DsgError>
where
    D: de::Deserializer<'de, Error = serde_json::Error>,
    S: Sink,
{
    let mut walk = Walk { sink, failed: None, arrays: [false; 2] };
    let outcome = Top(&mut walk).deserialize(d);
    if let Some(e) = walk.failed {
        return Err(e);
    }
    outcome.map_err(syntax)?;
    match walk.arrays {
        [false, _] => Err(missing("nodes")),
        [_, false] => Err(missing("edges")),
        _ => Ok(()),
    }
}

fn missing(name: &str) -> DsgError {
    DsgError::at(&[], format!("missing field `{name}`"))
}

/// serde_json's own error (invalid or truncated JSON), with its line and column.
fn syntax(e: serde_json::Error) -> DsgError {
    let at = format!(" at line {} column {}", e.line(), e.column());
    DsgError {
        message: format!("invalid JSON: {}", e.to_string().trim_end_matches(&at)),
        path: String::new(),
        position: Some((e.line().max(1), e.column().max(1))),
        steps: None,
    }
}

struct Walk<'s, S> {
    sink: &'s mut S,
    /// The sink's error, which stops the walk (serde only carries its own).
    failed: Option<DsgError>,
    /// Whether `nodes` and `edges` were read.
    arrays: [bool; 2],
}

impl<S: Sink> Walk<'_, S> {
    /// Keeps the sink's error and gives serde one to stop with.
    fn fail<E: de::Error>(&mut self, e: DsgError) -> E {
        self.failed = Some(e);
        E::custom("stopped")
    }

    /// A value of the wrong kind where the document needs an object or an array.
    fn wrong<E: de::Error>(&mut self, path: &[Step], message: String) -> E {
        self.fail(DsgError::at(path, message))
    }
}

/// The top-level object.
struct Top<'w, 's, S>(&'w mut Walk<'s, S>);

/// The `nodes` or `edges` array.
struct Records<'w, 's, S> {
    walk: &'w mut Walk<'s, S>,
    nodes: bool,
}

/// Accepts a value of any other kind than the one expected, to say which it was.
macro_rules! refuse_other_kinds {
    ($what:literal) => {
        fn visit_bool<E: de::Error>(self, v: bool) -> Result<Self::Value, E> {
            Err(self.refuse(format!("`{v}`")))
        }
        fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
            Err(self.refuse(format!("the number {v}")))
        }
        fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
            Err(self.refuse(format!("the number {v}")))
        }
        fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
            Err(self.refuse(format!("the number {}", Json::from(v))))
        }
        fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
            Err(self.refuse(format!("the string {v:?}")))
        }
        fn visit_unit<E: de::Error>(self) -> Result<Self::Value, E> {
            Err(self.refuse("null".into()))
        }
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            f.write_str($what)
        }
    };
}

impl<S: Sink> Top<'_, '_, S> {
    fn refuse<E: de::Error>(self, found: String) -> E {
        self.0.wrong(&[], format!("expected an object, found {found}"))
    }
}

impl<'de, S: Sink> DeserializeSeed<'de> for Top<'_, '_, S> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de, S: Sink> Visitor<'de> for Top<'_, '_, S> {
    type Value = ();
    refuse_other_kinds!("a scene graph object");

    fn visit_seq<A: SeqAccess<'de>>(self, _: A) -> Result<(), A::Error> {
        Err(self.refuse("an array".into()))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        while let Some(key) = map.next_key::<String>()? {
            let nodes = key == "nodes";
            if nodes || key == "edges" {
                map.next_value_seed(Records { walk: &mut *self.0, nodes })?;
                self.0.arrays[usize::from(!nodes)] = true;
            } else {
                let value: Json = map.next_value()?;
                if let Err(e) = self.0.sink.top_field(key, value) {
                    return Err(self.0.fail(e));
                }
            }
        }
        Ok(())
    }
}

impl<S: Sink> Records<'_, '_, S> {
    fn name(&self) -> &'static str {
        if self.nodes {
            "nodes"
        } else {
            "edges"
        }
    }

    fn refuse<E: de::Error>(self, _found: String) -> E {
        let name = self.name();
        self.walk.wrong(&[Step::Key(name.into())], format!("`{name}` must be an array"))
    }
}

impl<'de, S: Sink> DeserializeSeed<'de> for Records<'_, '_, S> {
    type Value = ();
    fn deserialize<D: de::Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de, S: Sink> Visitor<'de> for Records<'_, '_, S> {
    type Value = ();
    refuse_other_kinds!("an array of records");

    fn visit_map<A: MapAccess<'de>>(self, _: A) -> Result<(), A::Error> {
        Err(self.refuse("an object".into()))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut index = 0;
        while let Some(value) = seq.next_element::<Json>()? {
            let path = [Step::Key(self.name().into()), Step::Index(index)];
            let done = match value {
                Json::Object(record) if self.nodes => self.walk.sink.node(index, record),
                Json::Object(record) => self.walk.sink.edge(index, record),
                other => Err(DsgError::at(&path, format!("expected an object, found {}", crate::json::kind(&other)))),
            };
            if let Err(e) = done {
                return Err(self.walk.fail(e));
            }
            index += 1;
        }
        Ok(())
    }
}
