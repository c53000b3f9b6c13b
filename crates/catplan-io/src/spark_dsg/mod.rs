//! Spark-DSG scene graphs (the 3D scene graphs MIT SPARK's Hydra builds) in and out, in their
//! JSON form: [`import`] reads a file into a C-set over the `SceneGraph` schema of
//! `examples/scenegraph/dsg.cat` ([`ONTOLOGY`]), [`export`] writes such a C-set back.
//!
//! The file is read as a stream ([`import_reader`], [`import_file`]): one node or edge record
//! at a time, never the whole JSON tree or text. Both JSON forms are read: the legacy one (`layer_ids`, `mesh_layer_id`) and the current one
//! (`SPARK_DSG_header`, `layer_keys`, `layer_names`, nodes with a `partition`). A node becomes
//! an element of its layer's type (Building, Room, Place, Object or Agent) with its id, name,
//! semantic label, position and bounding-box type and centre as columns; whatever else the file
//! says about it is kept verbatim as JSON in its `*_extra` column. An edge inside a layer is a
//! relation element with its weight; an edge between layers is a part-of fact (`ObjectAt`,
//! `PlaceInRoom`, ...) whose JSON record is kept in the child's `*_parent_edges` column. So
//! export after import writes every node, edge and field of the file again (numbers as
//! numbers: an integer where a float was expected comes back as a float).
//!
//! The robot's task state is derived, not read: one `Robot` per agent prefix, placed
//! (`RobotAt`) where its latest pose is; `RobotAt`, `Holding` and `Inside` are not exported.

mod locate;
mod read;
mod stream;
mod write;

pub use locate::Step;
pub use read::{binary_form_error, import, import_bytes, import_file, import_reader};
pub use write::export;

use catplan_core::{AttrId, CSet, HomId, ObId, Schema};
use thiserror::Error;

/// The shipped ontology, `examples/scenegraph/dsg.cat`: the schema `SceneGraph`.
pub const ONTOLOGY: &str = include_str!("../../../../examples/scenegraph/dsg.cat");

/// The name of the ontology's schema.
pub const SCHEMA: &str = "SceneGraph";

/// A scene graph file that cannot be read (or a C-set that cannot be written as one): what is
/// wrong, where in the document, and at which line and column of the text.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error("{}{message}{}", position.map_or(String::new(), |(l, c)| format!("{l}:{c}: ")), if path.is_empty() { String::new() } else { format!(" (at {path})") })]
pub struct DsgError {
    /// What is wrong.
    pub message: String,
    /// The JSON path of the bad value, as `$.nodes[3].id` (empty when there is none).
    pub path: String,
    /// The 1-based line and column in the file, when the error has a place in it.
    pub position: Option<(usize, usize)>,
    /// The path as steps, for an error about a value of the document (`None` for one about
    /// the schema or the file as a whole); [`DsgError::locate`] finds its line and column.
    pub steps: Option<Vec<Step>>,
}

impl DsgError {
    /// An error with no place in a text.
    fn plain(message: impl Into<String>) -> DsgError {
        DsgError { message: message.into(), path: String::new(), position: None, steps: None }
    }

    /// An error about the value at `path` of the document (its line and column found later).
    fn at(path: &[Step], message: impl Into<String>) -> DsgError {
        DsgError { message: message.into(), path: locate::path_text(path), position: None, steps: Some(path.to_vec()) }
    }

    /// The error with the line and column of its value in `text`, the document it was read
    /// from (a streamed reader does not keep the text: the caller reads it again on failure).
    pub fn locate(mut self, text: &str) -> DsgError {
        if let (None, Some(steps)) = (self.position, &self.steps) {
            self.position = Some(locate::line_col(text, steps));
        }
        self
    }
}

/// A layer's node type in the ontology: its object type, the prefix of its columns, the
/// Spark-DSG attribute class and layer it is written with by default.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Kind {
    pub ob: &'static str,
    pub prefix: &'static str,
    pub class: &'static str,
    pub layer: u64,
    /// Has name, semantic label and bounding box (all but agent poses).
    pub semantic: bool,
}

/// The node types, in the order export writes them (Spark-DSG's: by layer, then id).
pub(crate) const KINDS: [Kind; 5] = [
    Kind { ob: "Object", prefix: "object", class: "ObjectNodeAttributes", layer: 2, semantic: true },
    Kind { ob: "Agent", prefix: "agent", class: "AgentNodeAttributes", layer: 2, semantic: false },
    Kind { ob: "Place", prefix: "place", class: "PlaceNodeAttributes", layer: 3, semantic: true },
    Kind { ob: "Room", prefix: "room", class: "RoomNodeAttributes", layer: 4, semantic: true },
    Kind { ob: "Building", prefix: "building", class: "SemanticNodeAttributes", layer: 5, semantic: true },
];
pub(crate) const OBJECT: usize = 0;
pub(crate) const AGENT: usize = 1;
pub(crate) const PLACE: usize = 2;
pub(crate) const ROOM: usize = 3;
pub(crate) const BUILDING: usize = 4;

/// Part-of between layers: (child kind, parent kind, relation, child leg, parent leg).
pub(crate) const PART_OF: [(usize, usize, &str, &str, &str); 5] = [
    (OBJECT, PLACE, "ObjectAt", "at_object", "at_place"),
    (OBJECT, ROOM, "ObjectInRoom", "in_room_object", "object_room"),
    (AGENT, PLACE, "AgentAt", "pose", "pose_place"),
    (PLACE, ROOM, "PlaceInRoom", "in_room_place", "in_room"),
    (ROOM, BUILDING, "RoomInBuilding", "in_building_room", "in_building"),
];

/// The edge relation inside a layer of a kind: `PlaceEdge`, ...
pub(crate) fn edge_ob(kind: &Kind) -> String {
    format!("{}Edge", kind.ob)
}

/// The schema's parts that hold a node kind: its type and columns.
pub(crate) struct NodeCols {
    pub ob: ObId,
    pub id: AttrId,
    pub x: [AttrId; 3],
    pub extra: AttrId,
    /// Name, label, box type, box centre (semantic kinds only).
    pub semantic: Option<(AttrId, AttrId, AttrId, [AttrId; 3])>,
    pub parent_edges: Option<AttrId>,
}

/// The schema's parts of an edge relation inside a layer.
pub(crate) struct EdgeCols {
    pub ob: ObId,
    pub source: HomId,
    pub target: HomId,
    pub weight: AttrId,
    pub weighted: AttrId,
    pub extra: AttrId,
}

/// The schema's parts of a part-of fact between layers.
pub(crate) struct PartOfCols {
    pub child_kind: usize,
    pub parent_kind: usize,
    pub ob: ObId,
    pub child: HomId,
    pub parent: HomId,
}

/// Everything the translation needs of the `SceneGraph` schema, looked up by name.
pub(crate) struct Cols {
    pub nodes: Vec<NodeCols>,
    pub edges: Vec<EdgeCols>,
    pub part_of: Vec<PartOfCols>,
    pub graph: ObId,
    pub graph_extra: AttrId,
    pub robot: ObId,
    pub robot_prefix: AttrId,
    pub pose_of: HomId,
    pub robot_at: (ObId, HomId, HomId),
}

impl Cols {
    /// Looks the ontology's names up in `s`, or says which one is missing.
    pub fn of(s: &Schema) -> Result<Cols, DsgError> {
        let l = Lookup(s);
        let mut nodes = Vec::new();
        let mut edges = Vec::new();
        for k in &KINDS {
            let p = k.prefix;
            let xyz = |l: &Lookup, base: &str| -> Result<[AttrId; 3], DsgError> {
                Ok([l.attr(&format!("{base}_x"))?, l.attr(&format!("{base}_y"))?, l.attr(&format!("{base}_z"))?])
            };
            let semantic = if k.semantic {
                let bbox = format!("{p}_bbox");
                Some((l.attr(&format!("{p}_name"))?, l.attr(&format!("{p}_label"))?, l.attr(&bbox)?, xyz(&l, &bbox)?))
            } else {
                None
            };
            let parent_edges = if k.ob == "Building" { None } else { Some(l.attr(&format!("{p}_parent_edges"))?) };
            nodes.push(NodeCols {
                ob: l.ob(k.ob)?,
                id: l.attr(&format!("{p}_id"))?,
                x: xyz(&l, p)?,
                extra: l.attr(&format!("{p}_extra"))?,
                semantic,
                parent_edges,
            });
            edges.push(EdgeCols {
                ob: l.ob(&edge_ob(k))?,
                source: l.hom(&format!("{p}_source"))?,
                target: l.hom(&format!("{p}_target"))?,
                weight: l.attr(&format!("{p}_edge_weight"))?,
                weighted: l.attr(&format!("{p}_edge_weighted"))?,
                extra: l.attr(&format!("{p}_edge_extra"))?,
            });
        }
        let part_of = PART_OF
            .iter()
            .map(|&(c, p, ob, child, parent)| {
                Ok(PartOfCols {
                    child_kind: c,
                    parent_kind: p,
                    ob: l.ob(ob)?,
                    child: l.hom(child)?,
                    parent: l.hom(parent)?,
                })
            })
            .collect::<Result<_, DsgError>>()?;
        Ok(Cols {
            nodes,
            edges,
            part_of,
            graph: l.ob("Graph")?,
            graph_extra: l.attr("graph_extra")?,
            robot: l.ob("Robot")?,
            robot_prefix: l.attr("robot_prefix")?,
            pose_of: l.hom("pose_of")?,
            robot_at: (l.ob("RobotAt")?, l.hom("robot")?, l.hom("robot_place")?),
        })
    }

    /// The part-of relation from a child kind to a parent kind, if the ontology has one.
    pub fn part_of(&self, child: usize, parent: usize) -> Option<&PartOfCols> {
        self.part_of.iter().find(|p| p.child_kind == child && p.parent_kind == parent)
    }
}

struct Lookup<'a>(&'a Schema);

impl Lookup<'_> {
    fn missing(&self, what: &str, name: &str) -> DsgError {
        DsgError::plain(format!(
            "the schema is not the scene-graph ontology ({SCHEMA} of dsg.cat): it has no {what} `{name}`"
        ))
    }
    fn ob(&self, name: &str) -> Result<ObId, DsgError> {
        self.0.ob_by_name(name).ok_or_else(|| self.missing("object type", name))
    }
    fn hom(&self, name: &str) -> Result<HomId, DsgError> {
        self.0.hom_by_name(name).ok_or_else(|| self.missing("morphism", name))
    }
    fn attr(&self, name: &str) -> Result<AttrId, DsgError> {
        self.0.attr_by_name(name).ok_or_else(|| self.missing("attribute", name))
    }
}

/// The element name of a node: its symbol without parentheses (`p6` for `p(6)`), or `id<id>`
/// when the id's top byte is not a letter (no symbol name has two letters).
pub fn node_label(id: u64) -> String {
    let c = (id >> 56) as u8;
    if c.is_ascii_alphabetic() {
        format!("{}{}", c as char, id & ((1 << 56) - 1))
    } else {
        format!("id{id}")
    }
}

/// Counts of what a C-set holds, per node type and in edges, for summaries.
pub fn summary(x: &CSet) -> String {
    let s = x.schema();
    let count = |name: &str| s.ob_by_name(name).map_or(0, |o| x.n_parts(o));
    let nodes: Vec<String> = KINDS.iter().map(|k| format!("{} {}", count(k.ob), k.ob)).collect();
    let intra: u32 = KINDS.iter().map(|k| count(&edge_ob(k))).sum();
    let inter: u32 = PART_OF.iter().map(|p| count(p.2)).sum();
    let total: u32 = KINDS.iter().map(|k| count(k.ob)).sum();
    format!("{total} nodes ({}), {} edges ({intra} inside layers, {inter} between)", nodes.join(", "), intra + inter)
}
