//! Reading a Spark-DSG JSON file into a C-set over the `SceneGraph` schema, one record at a
//! time as [`stream`](super::stream) walks the document.

use super::locate::Step;
use super::stream::{walk, Sink};
use super::{node_label, Cols, DsgError, AGENT, BUILDING, KINDS, OBJECT, PLACE, ROOM};
use crate::json::kind;
use catplan_core::{AttrId, CSet, Part, Schema, Value};
use serde_json::{Map, Value as Json};
use std::collections::HashMap;
use std::io::{BufReader, Read};
use std::path::Path;
use std::sync::Arc;

/// Reads a scene graph from the bytes of a file: refuses Spark-DSG's binary form (naming the
/// conversion to JSON) and text that is not UTF-8, then calls [`import`].
///
/// # Errors
/// A [`DsgError`] saying what is wrong and where.
pub fn import_bytes(schema: &Arc<Schema>, bytes: &[u8]) -> Result<CSet, DsgError> {
    match std::str::from_utf8(bytes) {
        Ok(text) if !is_binary(bytes) => import(schema, text),
        _ => Err(binary_form_error()),
    }
}

/// Whether a file starts as Spark-DSG's binary form does (a msgpack header).
fn is_binary(start: &[u8]) -> bool {
    start.first().is_some_and(|&b| b == 0xdd || b == 0xdc)
}

/// The error for Spark-DSG's binary form (`.sparkdsg`), naming the conversion to JSON.
pub fn binary_form_error() -> DsgError {
    DsgError::plain(
        "this is Spark-DSG's binary form (.sparkdsg); catplan reads its JSON form: convert it with \
         Spark-DSG's Python bindings, `python3 -c \"import spark_dsg; \
         spark_dsg.DynamicSceneGraph.load('scene.sparkdsg').save('scene.json')\"` (saving to a .json \
         path writes JSON)",
    )
}

/// Reads a Spark-DSG scene graph (legacy or current JSON form) into a C-set over `schema`,
/// which must hold the ontology of `dsg.cat`. Elements are labelled by their node symbols
/// (`p6`, `O11`, `R0`), robots `robot_a` by their prefix.
///
/// # Errors
/// A [`DsgError`] with the line and column: invalid or truncated JSON, a value of the wrong
/// type, a node of an unknown layer, a duplicate id, an edge whose end is no node, or an edge
/// between layers the ontology does not relate.
pub fn import(schema: &Arc<Schema>, text: &str) -> Result<CSet, DsgError> {
    read_with(schema, &mut serde_json::Deserializer::from_str(text)).map_err(|e| e.locate(text))
}

/// [`import`] from a reader, streamed: memory for the C-set, not for the text or its JSON tree.
///
/// # Errors
/// As [`import`], but an error found after its value was read carries the JSON path and no
/// line and column: [`DsgError::locate`] finds them in the text ([`import_file`] does).
pub fn import_reader(schema: &Arc<Schema>, reader: impl Read) -> Result<CSet, DsgError> {
    read_with(schema, &mut serde_json::Deserializer::from_reader(BufReader::new(reader)))
}

/// [`import_reader`] on a file: refuses the binary form, and on an error reads the file again
/// to give its line and column.
///
/// # Errors
/// As [`import`], and a file that cannot be read.
pub fn import_file(schema: &Arc<Schema>, path: &Path) -> Result<CSet, DsgError> {
    let cannot = |e: std::io::Error| DsgError::plain(format!("cannot read: {e}"));
    let mut file = std::fs::File::open(path).map_err(cannot)?;
    let mut first = [0u8; 1];
    let n = file.read(&mut first).map_err(cannot)?;
    if is_binary(&first[..n]) {
        return Err(binary_form_error());
    }
    import_reader(schema, (&first[..n]).chain(file)).map_err(|e| match (e.position, std::fs::read(path)) {
        (None, Ok(bytes)) => e.locate(&String::from_utf8_lossy(&bytes)),
        _ => e,
    })
}

fn read_with<'de, R: serde_json::de::Read<'de>>(
    schema: &Arc<Schema>,
    d: &mut serde_json::Deserializer<R>,
) -> Result<CSet, DsgError> {
    let cols = Cols::of(schema)?;
    let mut r = Reader {
        cols: &cols,
        x: CSet::new(schema.clone()),
        nodes: HashMap::new(),
        parent_edges: HashMap::new(),
        layer_ids: None,
        layer_keys: None,
        declared: None,
        node_layers: Vec::new(),
        edges: Vec::new(),
        rest: Map::new(),
    };
    walk(&mut *d, &mut r)?;
    d.end().map_err(|e| DsgError {
        message: format!("invalid JSON: text after the scene graph ({e})"),
        path: String::new(),
        position: Some((e.line().max(1), e.column().max(1))),
        steps: None,
    })?;
    r.read_edges()?;
    Ok(r.finish())
}

/// A node read so far: its kind and part.
#[derive(Clone, Copy)]
struct NodeRef {
    kind: usize,
    part: Part,
}

struct Reader<'a> {
    cols: &'a Cols,
    x: CSet,
    nodes: HashMap<u64, NodeRef>,
    /// The JSON records of the edges to each child node's parents.
    parent_edges: HashMap<u64, Vec<Json>>,
    /// The layers the file declares (`layer_ids`, legacy; `layer_keys`, current).
    layer_ids: Option<Json>,
    layer_keys: Option<Json>,
    /// The declared layers, once a node needed them (`None` while the file has declared none).
    declared: Option<Vec<u64>>,
    /// Each node's layer, checked again once the whole file is read (the layers may come
    /// after the nodes).
    node_layers: Vec<u64>,
    /// The edge records (compact JSON), read once every node is known.
    edges: Vec<Box<str>>,
    /// The top-level fields other than nodes and edges.
    rest: Map<String, Json>,
}

/// A path under construction, for errors.
type At = Vec<Step>;

fn at(base: &[Step], step: Step) -> At {
    let mut p = base.to_vec();
    p.push(step);
    p
}

fn key(k: &str) -> Step {
    Step::Key(k.into())
}

impl Sink for Reader<'_> {
    fn node(&mut self, index: usize, record: Map<String, Json>) -> Result<(), DsgError> {
        self.read_node(record, &[key("nodes"), Step::Index(index)])
    }

    fn edge(&mut self, _index: usize, record: Map<String, Json>) -> Result<(), DsgError> {
        self.edges.push(Json::Object(record).to_string().into_boxed_str());
        Ok(())
    }

    fn top_field(&mut self, name: String, value: Json) -> Result<(), DsgError> {
        match name.as_str() {
            "layer_ids" => self.layer_ids = Some(value.clone()),
            "layer_keys" => self.layer_keys = Some(value.clone()),
            _ => {}
        }
        self.rest.insert(name, value);
        Ok(())
    }
}

impl Reader<'_> {
    fn err(&self, path: &[Step], message: impl Into<String>) -> DsgError {
        DsgError::at(path, message)
    }

    fn field<'j>(&self, m: &'j Map<String, Json>, name: &str, path: &[Step]) -> Result<&'j Json, DsgError> {
        m.get(name).ok_or_else(|| self.err(path, format!("missing field `{name}`")))
    }

    fn uint(&self, v: &Json, path: &[Step]) -> Result<u64, DsgError> {
        v.as_u64().ok_or_else(|| self.err(path, format!("expected a non-negative integer, found {}", kind(v))))
    }

    fn float(&self, v: &Json, path: &[Step]) -> Result<f64, DsgError> {
        v.as_f64().ok_or_else(|| self.err(path, format!("expected a number, found {}", kind(v))))
    }

    /// An object, taken apart (the reader consumes the record: no copies).
    fn take_obj(&self, v: Json, path: &[Step]) -> Result<Map<String, Json>, DsgError> {
        match v {
            Json::Object(m) => Ok(m),
            other => Err(self.err(path, format!("expected an object, found {}", kind(&other)))),
        }
    }

    /// Checks every node's layer against the declared ones, then reads the edges (the file
    /// may list them before the nodes) and keeps the other top-level fields.
    fn read_edges(&mut self) -> Result<(), DsgError> {
        let layers = self.layers()?;
        for (i, layer) in self.node_layers.iter().enumerate() {
            if !layers.contains(layer) {
                let path = [key("nodes"), Step::Index(i), key("layer")];
                return Err(self.err(&path, format!("layer {layer} is not among the file's layers {layers:?}")));
            }
        }
        for (i, e) in std::mem::take(&mut self.edges).into_iter().enumerate() {
            let record: Json = serde_json::from_str(&e).map_err(|e| DsgError::plain(e.to_string()))?;
            self.edge(record, &[key("edges"), Step::Index(i)])?;
        }
        let rest = std::mem::take(&mut self.rest);
        let g = self.x.add_part(self.cols.graph);
        self.x.set_attr(g, self.cols.graph_extra, json_value(&Json::Object(rest)));
        self.x.set_label(self.cols.graph, g, Some(Arc::from("graph")));
        Ok(())
    }

    /// The layers declared so far, read once (`None` if the file has declared none yet).
    fn declared(&mut self) -> Result<Option<&[u64]>, DsgError> {
        if self.declared.is_none() && (self.layer_ids.is_some() || self.layer_keys.is_some()) {
            self.declared = Some(self.layers()?);
        }
        Ok(self.declared.as_deref())
    }

    /// The layer ids the file declares: `layer_ids` (legacy) or `layer_keys` (current).
    fn layers(&self) -> Result<Vec<u64>, DsgError> {
        let (name, list) = match (&self.layer_ids, &self.layer_keys) {
            (Some(l), _) => ("layer_ids", l),
            (None, Some(l)) => ("layer_keys", l),
            (None, None) => {
                return Err(self.err(&[], "not a Spark-DSG scene graph: neither `layer_ids` nor `layer_keys`"));
            }
        };
        let items = list.as_array().ok_or_else(|| self.err(&[key(name)], format!("`{name}` must be an array")))?;
        items
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let path = [key(name), Step::Index(i)];
                match v.as_object() {
                    Some(m) => self.uint(self.field(m, "layer", &path)?, &at(&path, key("layer"))),
                    None => self.uint(v, &path),
                }
            })
            .collect()
    }

    fn read_node(&mut self, mut m: Map<String, Json>, path: &[Step]) -> Result<(), DsgError> {
        let id_path = at(path, key("id"));
        let id = self.uint(self.field(&m, "id", path)?, &id_path)?;
        if i64::try_from(id).is_err() {
            return Err(self.err(&id_path, format!("node id {id} does not fit catplan's 64-bit signed Int")));
        }
        if self.nodes.contains_key(&id) {
            return Err(self.err(&id_path, format!("a second node with id {id}")));
        }
        let layer_path = at(path, key("layer"));
        let layer = self.uint(self.field(&m, "layer", path)?, &layer_path)?;
        if let Some(layers) = self.declared()?.filter(|l| !l.contains(&layer)) {
            return Err(DsgError::at(&layer_path, format!("layer {layer} is not among the file's layers {layers:?}")));
        }
        self.node_layers.push(layer);
        let attrs_path = at(path, key("attributes"));
        let attrs = m.remove("attributes").ok_or_else(|| self.err(path, "missing field `attributes`"))?;
        let mut attrs = self.take_obj(attrs, &attrs_path)?;
        let class = attrs.get("type").and_then(Json::as_str).unwrap_or("");
        let kind = match layer {
            5 => BUILDING,
            4 => ROOM,
            3 | 20 => PLACE,
            2 if class == "AgentNodeAttributes" => AGENT,
            2 => OBJECT,
            _ => {
                return Err(self.err(
                    &layer_path,
                    format!("unknown layer {layer}: the ontology has buildings (5), rooms (4), places (3, 20), objects and agents (2)"),
                ))
            }
        };
        let c = &self.cols.nodes[kind];
        let part = self.x.add_part(c.ob);
        self.x.set_label(c.ob, part, Some(Arc::from(node_label(id))));
        self.x.set_attr(part, c.id, Value::Int(id as i64));
        let pos = self.vec3(attrs.remove("position"), &attrs_path, "position")?;
        for (a, v) in c.x.iter().zip(pos) {
            self.x.set_attr(part, *a, Value::Float(v));
        }
        if let Some(sem) = c.semantic {
            self.semantic(part, sem, &mut attrs, &attrs_path)?;
        }
        m.remove("id");
        m.insert("attributes".into(), Json::Object(attrs));
        self.x.set_attr(part, c.extra, json_value(&Json::Object(m)));
        self.nodes.insert(id, NodeRef { kind, part });
        Ok(())
    }

    /// Name, semantic label and bounding box (type and centre) into their columns; the rest of
    /// the box stays in `attrs`.
    fn semantic(
        &mut self,
        part: Part,
        (name, label, bbox, centre): (AttrId, AttrId, AttrId, [AttrId; 3]),
        attrs: &mut Map<String, Json>,
        path: &[Step],
    ) -> Result<(), DsgError> {
        let name_path = at(path, key("name"));
        let n = attrs.remove("name").ok_or_else(|| self.err(path, "missing field `name`"))?;
        let n = n.as_str().ok_or_else(|| self.err(&name_path, format!("expected a string, found {}", kind(&n))))?;
        self.x.set_attr(part, name, Value::str(n));
        let label_path = at(path, key("semantic_label"));
        let l = attrs.remove("semantic_label").ok_or_else(|| self.err(path, "missing field `semantic_label`"))?;
        let l = self.uint(&l, &label_path)?;
        self.x.set_attr(part, label, Value::Int(l as i64));
        let box_path = at(path, key("bounding_box"));
        let mut b = self.take_obj(attrs.remove("bounding_box").unwrap_or(Json::Null), &box_path)?;
        let ty = b.remove("type").ok_or_else(|| self.err(&box_path, "missing field `type`"))?;
        let ty = ty
            .as_str()
            .ok_or_else(|| self.err(&at(&box_path, key("type")), format!("expected a string, found {}", kind(&ty))))?;
        self.x.set_attr(part, bbox, Value::str(ty));
        let c = self.vec3(b.remove("world_P_center"), &box_path, "world_P_center")?;
        for (a, v) in centre.iter().zip(c) {
            self.x.set_attr(part, *a, Value::Float(v));
        }
        attrs.insert("bounding_box".into(), Json::Object(b));
        Ok(())
    }

    /// Three numbers: the field `name` (taken out of the object at `parent`).
    fn vec3(&self, v: Option<Json>, parent: &[Step], name: &str) -> Result<[f64; 3], DsgError> {
        let v = v.ok_or_else(|| self.err(parent, format!("missing field `{name}`")))?;
        let path = &at(parent, key(name));
        let a = v.as_array().filter(|a| a.len() == 3);
        let a = a.ok_or_else(|| self.err(path, format!("expected an array of 3 numbers, found {}", kind(&v))))?;
        let mut out = [0.0; 3];
        for (i, e) in a.iter().enumerate() {
            out[i] = self.float(e, &at(path, Step::Index(i)))?;
        }
        Ok(out)
    }

    fn edge(&mut self, e: Json, path: &[Step]) -> Result<(), DsgError> {
        let m = self.take_obj(e, path)?;
        let mut ends = [(0u64, NodeRef { kind: 0, part: 0 }); 2];
        for (i, end) in ["source", "target"].iter().enumerate() {
            let p = at(path, key(end));
            let id = self.uint(self.field(&m, end, path)?, &p)?;
            let node =
                *self.nodes.get(&id).ok_or_else(|| self.err(&p, format!("dangling edge: no node has id {id}")))?;
            ends[i] = (id, node);
        }
        let [(sid, s), (tid, t)] = ends;
        if s.kind == t.kind {
            return self.intra_edge(m, path, s, t);
        }
        let (child, parent) = if self.cols.part_of(s.kind, t.kind).is_some() { ((sid, s), t) } else { ((tid, t), s) };
        let Some(rel) = self.cols.part_of(child.1.kind, parent.kind) else {
            let (a, b) = (KINDS[s.kind].ob, KINDS[t.kind].ob);
            return Err(self.err(path, format!("an edge between a {a} and a {b}: the ontology relates no such layers")));
        };
        if self.x.part_with_legs(rel.ob, &[rel.child, rel.parent], &[child.1.part, parent.part]).is_some() {
            return Err(self.err(path, format!("a second edge between nodes {sid} and {tid}")));
        }
        let f = self.x.add_part(rel.ob);
        self.x.set_subpart(f, rel.child, child.1.part);
        self.x.set_subpart(f, rel.parent, parent.part);
        self.parent_edges.entry(child.0).or_default().push(Json::Object(m));
        Ok(())
    }

    fn intra_edge(&mut self, mut m: Map<String, Json>, path: &[Step], s: NodeRef, t: NodeRef) -> Result<(), DsgError> {
        let c = &self.cols.edges[s.kind];
        let info_path = at(path, key("info"));
        let info = m.remove("info").ok_or_else(|| self.err(path, "missing field `info`"))?;
        let mut info = self.take_obj(info, &info_path)?;
        let w = info.remove("weight").ok_or_else(|| self.err(&info_path, "missing field `weight`"))?;
        let w = self.float(&w, &at(&info_path, key("weight")))?;
        let flag = info.remove("weighted").ok_or_else(|| self.err(&info_path, "missing field `weighted`"))?;
        let flag = flag.as_bool().ok_or_else(|| {
            self.err(&at(&info_path, key("weighted")), format!("expected true or false, found {}", kind(&flag)))
        })?;
        let e = self.x.add_part(c.ob);
        self.x.set_subpart(e, c.source, s.part);
        self.x.set_subpart(e, c.target, t.part);
        self.x.set_attr(e, c.weight, Value::Float(w));
        self.x.set_attr(e, c.weighted, Value::Bool(flag));
        m.remove("source");
        m.remove("target");
        m.insert("info".into(), Json::Object(info));
        self.x.set_attr(e, c.extra, json_value(&Json::Object(m)));
        Ok(())
    }

    /// The parent-edge columns, the robots and where they are; no attribute variable is left.
    fn finish(mut self) -> CSet {
        for (&id, node) in &self.nodes {
            if let Some(a) = self.cols.nodes[node.kind].parent_edges {
                let list = self.parent_edges.remove(&id).unwrap_or_default();
                self.x.set_attr(node.part, a, json_value(&Json::Array(list)));
            }
        }
        self.robots();
        for t in self.x.schema().clone().attrtypes() {
            self.x.set_n_vars(t, 0);
        }
        self.x
    }

    /// One robot per agent prefix, each pose part of it, the robot at its latest pose's place.
    fn robots(&mut self) {
        let c = self.cols;
        let mut poses: Vec<(u64, Part)> =
            self.nodes.iter().filter(|(_, n)| n.kind == AGENT).map(|(&id, n)| (id, n.part)).collect();
        poses.sort_unstable();
        let (at_pose, at_place) =
            c.part_of(AGENT, PLACE).map(|p| (p.child, p.parent)).expect("PART_OF relates poses to places");
        let mut robots: Vec<(u8, Part)> = Vec::new();
        for &(id, pose) in &poses {
            let prefix = (id >> 56) as u8;
            let robot = match robots.iter().find(|r| r.0 == prefix) {
                Some(r) => r.1,
                None => {
                    let r = self.x.add_part(c.robot);
                    let name = if prefix.is_ascii_alphanumeric() {
                        format!("robot_{}", prefix as char)
                    } else {
                        format!("robot_{prefix}")
                    };
                    self.x.set_label(c.robot, r, Some(Arc::from(name)));
                    self.x.set_attr(r, c.robot_prefix, Value::str(&(prefix as char).to_string()));
                    robots.push((prefix, r));
                    r
                }
            };
            self.x.set_subpart(pose, c.pose_of, robot);
        }
        for &(prefix, robot) in &robots {
            let latest =
                poses.iter().rev().filter(|(id, _)| (id >> 56) as u8 == prefix).find_map(|&(_, pose)| {
                    self.x.incident(pose, at_pose).first().map(|&f| self.x.subpart(f, at_place))
                });
            if let Some(place) = latest {
                let (ob, h_robot, h_place) = c.robot_at;
                let f = self.x.add_part(ob);
                self.x.set_subpart(f, h_robot, robot);
                self.x.set_subpart(f, h_place, place);
            }
        }
    }
}

/// A JSON value as a string attribute (compact, the file's key order).
fn json_value(v: &Json) -> Value {
    Value::str(&v.to_string())
}
