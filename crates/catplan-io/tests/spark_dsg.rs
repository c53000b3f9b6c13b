//! Spark-DSG scene graphs: the apartment Hydra mapped imports with the counts its README gives,
//! export writes every node, edge and field back (legacy and current forms), import -> export
//! -> import and the written `.cat` give isomorphic C-sets, and bad files get located errors.

use catplan_core::{is_isomorphic, CSet, Schema};
use catplan_io::spark_dsg::{export, import, import_bytes, import_reader, ONTOLOGY, SCHEMA};
use serde_json::{json, Value as Json};
use std::sync::Arc;

const APARTMENT: &str = include_str!("../../../tests/data/scenegraphs/apartment_dsg.json");

fn schema() -> Arc<Schema> {
    let loaded = catplan_lang::load_source("dsg.cat", ONTOLOGY);
    assert!(loaded.diagnostics.is_empty(), "{}", catplan_lang::render_all(&loaded.sources, &loaded.diagnostics));
    loaded.module.schema(SCHEMA).expect("the ontology's schema").schema.clone()
}

fn count(x: &CSet, ob: &str) -> u32 {
    x.n_parts(x.schema().ob_by_name(ob).unwrap())
}

/// The file's nodes by id, its edges as a sorted list, and its other top-level fields.
fn canonical(text: &str) -> Json {
    let mut doc: Json = serde_json::from_str(text).unwrap();
    doc.sort_all_objects();
    let top = doc.as_object_mut().unwrap();
    let nodes: serde_json::Map<String, Json> =
        top.remove("nodes").unwrap().as_array().unwrap().iter().map(|n| (n["id"].to_string(), n.clone())).collect();
    let mut edges: Vec<String> = top.remove("edges").unwrap().as_array().unwrap().iter().map(Json::to_string).collect();
    edges.sort();
    json!({"nodes": nodes, "edges": edges, "rest": top})
}

/// Asserts that two files hold the same nodes, edges and fields, naming the first difference.
fn same(a: &str, b: &str) {
    let (a, b) = (canonical(a), canonical(b));
    assert_eq!(a["rest"], b["rest"]);
    let (na, nb) = (a["nodes"].as_object().unwrap(), b["nodes"].as_object().unwrap());
    assert_eq!(na.len(), nb.len());
    for (id, n) in na {
        assert_eq!(Some(n), nb.get(id), "node {id}");
    }
    assert_eq!(a["edges"].as_array().unwrap().len(), b["edges"].as_array().unwrap().len());
    for (x, y) in a["edges"].as_array().unwrap().iter().zip(b["edges"].as_array().unwrap()) {
        assert_eq!(x, y);
    }
}

#[test]
fn apartment_imports_with_the_readme_counts() {
    let x = import(&schema(), APARTMENT).unwrap();
    let expected = [
        ("Place", 185),
        ("Object", 7),
        ("Agent", 102),
        ("Room", 1),
        ("Building", 1),
        ("PlaceEdge", 396),
        ("PlaceInRoom", 135),
        ("AgentEdge", 101),
        ("RoomInBuilding", 1),
        ("ObjectEdge", 0),
        ("RoomEdge", 0),
        ("Robot", 1),
        ("RobotAt", 1),
    ];
    for (ob, n) in expected {
        assert_eq!(count(&x, ob), n, "{ob}");
    }
    // 109 place-object/agent edges.
    assert_eq!(count(&x, "ObjectAt") + count(&x, "AgentAt"), 109);
    let s = x.schema();
    let (object, label) = (s.ob_by_name("Object").unwrap(), s.attr_by_name("object_label").unwrap());
    let mut labels: Vec<String> = x.parts(object).map(|p| format!("{:?}", x.attr(p, label))).collect();
    labels.sort();
    assert_eq!(labels.join(" "), "Int(11) Int(11) Int(16) Int(16) Int(5) Int(5) Int(5)");
    // Labelled by node symbol: O(24) is `O24`, with its id kept.
    let (ob, part) = x.find_label("O24").unwrap();
    assert_eq!(ob, object);
    assert_eq!(
        format!("{:?}", x.attr(part, s.attr_by_name("object_id").unwrap())),
        format!("Int({})", (79u64 << 56) + 24)
    );
    x.validate().unwrap();
}

#[test]
fn export_after_import_keeps_every_node_edge_and_field() {
    let s = schema();
    let x = import(&s, APARTMENT).unwrap();
    let out = export(&x).unwrap();
    same(&out, APARTMENT);
    // And again: import -> export -> import is the same C-set up to isomorphism.
    let y = import(&s, &out).unwrap();
    assert!(is_isomorphic(&x, &y, true));
}

#[test]
fn written_cat_text_elaborates_to_the_imported_scene() {
    let x = import(&schema(), APARTMENT).unwrap();
    let text = format!("{ONTOLOGY}\n{}", catplan_lang::instance_text("scene", SCHEMA, &x));
    let loaded = catplan_lang::load_source("scene.cat", text);
    assert!(loaded.diagnostics.is_empty(), "{}", catplan_lang::render_all(&loaded.sources, &loaded.diagnostics));
    let back = &loaded.module.instance("scene").unwrap().cset;
    // The text names every element (edges and facts too), so compare without labels; the
    // node ids are attributes, and the export is the file again.
    assert!(is_isomorphic(&x, back, false));
    same(&export(back).unwrap(), APARTMENT);
}

/// The apartment in Spark-DSG's current form: a header, layer keys and names, partitions.
fn current_form() -> String {
    let mut doc: Json = serde_json::from_str(APARTMENT).unwrap();
    let top = doc.as_object_mut().unwrap();
    top.remove("layer_ids");
    top.remove("mesh_layer_id");
    top.insert(
        "SPARK_DSG_header".into(),
        json!({"project_name": "main", "version": {"major": 1, "minor": 0, "patch": 6}}),
    );
    top.insert(
        "layer_keys".into(),
        json!([{"layer": 2, "partition": 0}, {"layer": 3, "partition": 0}, {"layer": 4, "partition": 0}, {"layer": 5, "partition": 0}]),
    );
    top.insert(
        "layer_names".into(),
        json!({"OBJECTS": {"layer": 2, "partition": 0}, "PLACES": {"layer": 3, "partition": 0},
               "ROOMS": {"layer": 4, "partition": 0}, "BUILDINGS": {"layer": 5, "partition": 0}}),
    );
    top.insert("metadata".into(), json!({"note": "kept"}));
    for n in top["nodes"].as_array_mut().unwrap() {
        let agent = n["attributes"]["type"] == "AgentNodeAttributes";
        let n = n.as_object_mut().unwrap();
        n.insert("partition".into(), json!(if agent { 97 } else { 0 }));
        n.remove("prefix");
        n.remove("timestamp");
    }
    doc.to_string()
}

#[test]
fn current_form_reads_and_round_trips() {
    let s = schema();
    let text = current_form();
    let x = import(&s, &text).unwrap();
    assert_eq!((count(&x, "Place"), count(&x, "Agent"), count(&x, "PlaceEdge")), (185, 102, 396));
    let out = export(&x).unwrap();
    assert!(out.contains("\"SPARK_DSG_header\"") && !out.contains("\"layer_ids\""));
    same(&out, &text);
}

#[test]
fn fields_the_ontology_has_no_column_for_round_trip() {
    let mut doc: Json = serde_json::from_str(APARTMENT).unwrap();
    doc["nodes"][0]["attributes"]["my_field"] = json!({"deep": [1, 2.5, null, "x"]});
    doc["nodes"][0]["my_node_field"] = json!(true);
    doc["edges"][0]["info"]["my_edge_field"] = json!("kept");
    let text = doc.to_string();
    let out = export(&import(&schema(), &text).unwrap()).unwrap();
    same(&out, &text);
    assert!(out.contains("\"my_field\":{\"deep\":[1,2.5,null,\"x\"]}"));
}

/// The apartment with objects directly under its room (an edge room -> object, as Hydra may
/// write): a new object in the room at no place, and an object both at a place and in the room.
fn objects_under_the_room() -> String {
    let mut doc: Json = serde_json::from_str(APARTMENT).unwrap();
    let nodes = doc["nodes"].as_array().unwrap();
    let room = nodes.iter().find(|n| n["layer"] == 4).unwrap()["id"].clone();
    let object = nodes.iter().find(|n| n["attributes"]["type"] == "ObjectNodeAttributes").unwrap().clone();
    let mut loose = object.clone();
    loose["id"] = json!(object["id"].as_u64().unwrap() + 1000);
    doc["nodes"].as_array_mut().unwrap().push(loose.clone());
    for child in [&loose["id"], &object["id"]] {
        let edge = json!({"source": room, "target": child, "info": {"type": "EdgeAttributes", "weight": 1.0, "weighted": false}});
        doc["edges"].as_array_mut().unwrap().push(edge);
    }
    doc.to_string()
}

#[test]
fn objects_directly_under_a_room_round_trip() {
    let s = schema();
    let text = objects_under_the_room();
    let x = import(&s, &text).unwrap();
    assert_eq!((count(&x, "Object"), count(&x, "ObjectInRoom"), count(&x, "ObjectAt")), (8, 2, 7));
    same(&export(&x).unwrap(), &text);
    // Through the `.cat` text as well.
    let cat = format!("{ONTOLOGY}\n{}", catplan_lang::instance_text("scene", SCHEMA, &x));
    let loaded = catplan_lang::load_source("scene.cat", cat);
    assert!(loaded.diagnostics.is_empty(), "{}", catplan_lang::render_all(&loaded.sources, &loaded.diagnostics));
    let back = &loaded.module.instance("scene").unwrap().cset;
    assert!(is_isomorphic(&x, back, false));
    same(&export(back).unwrap(), &text);
    assert!(is_isomorphic(&import(&s, &export(back).unwrap()).unwrap(), &x, true));
}

/// The error of importing `text`, as `line:col: message (at path)`.
fn error(text: &str) -> String {
    import(&schema(), text).map(|_| ()).unwrap_err().to_string()
}

#[test]
fn bad_files_get_located_errors() {
    // Truncated: serde_json's line and column.
    let e = error(&APARTMENT[..APARTMENT.len() / 2]);
    assert!(e.starts_with("1:") && e.contains("invalid JSON: EOF"), "{e}");
    let small = "{\"directed\": false, \"layer_ids\": [2, 3],\n \"nodes\": [\n  {\"id\": 8070450532247928838, \"layer\": 3, \"attributes\": {\"type\": \"PlaceNodeAttributes\", \"position\": [1.0, 2.0, 3.0], \"name\": \"\", \"semantic_label\": 0, \"bounding_box\": {\"type\": \"INVALID\", \"world_P_center\": [0.0, 0.0, 0.0]}}}\n ],\n \"edges\": []}";
    import(&schema(), small).unwrap();
    // A wrong type: the line and column of the value.
    let e = error(&small.replace("\"position\": [1.0, 2.0, 3.0]", "\"position\": [1.0, \"two\", 3.0]"));
    assert_eq!(e, "3:107: expected a number, found the string \"two\" (at $.nodes[0].attributes.position[1])");
    let e = error(&small.replace("\"id\": 8070450532247928838", "\"id\": \"p6\""));
    assert_eq!(e, "3:10: expected a non-negative integer, found the string \"p6\" (at $.nodes[0].id)");
    // A dangling edge end.
    let e = error(
        &small.replace("\"edges\": []", "\"edges\": [{\"source\": 8070450532247928838, \"target\": 17, \"info\": {}}]"),
    );
    assert_eq!(e, "5:54: dangling edge: no node has id 17 (at $.edges[0].target)");
    // A layer the file does not declare, and one the ontology does not know.
    let e = error(&small.replace("\"layer\": 3", "\"layer\": 4"));
    assert!(e.starts_with("3:40: layer 4 is not among the file's layers [2, 3]"), "{e}");
    let e = error(&small.replace("\"layer\": 3", "\"layer\": 7").replace("[2, 3]", "[2, 3, 7]"));
    assert!(e.starts_with("3:40: unknown layer 7"), "{e}");
    // A missing field, and an edge between layers the ontology does not relate.
    let e = error(&small.replace("\"name\": \"\", ", ""));
    assert!(e.starts_with("3:57: missing field `name`"), "{e}");
    let two = small.replace(
        "]}}}\n ],",
        "]}}},\n  {\"id\": 1, \"layer\": 2, \"attributes\": {\"type\": \"AgentNodeAttributes\", \"position\": [0.0, 0.0, 0.0]}}\n ],",
    );
    import(&schema(), &two).unwrap();
    let e = error(&two.replace(
        "\"edges\": []",
        "\"edges\": [{\"source\": 1, \"target\": 1, \"info\": {\"weight\": \"heavy\", \"weighted\": true}}]",
    ));
    assert!(e.contains("expected a number, found the string \"heavy\" (at $.edges[0].info.weight)"), "{e}");
    let e = error("[1, 2]");
    assert_eq!(e, "1:1: expected an object, found an array (at $)");
}

/// A reader that hands out a few bytes at a time, as a file or a pipe may.
struct Trickle<'a>(&'a [u8]);

impl std::io::Read for Trickle<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = buf.len().min(7).min(self.0.len());
        buf[..n].copy_from_slice(&self.0[..n]);
        self.0 = &self.0[n..];
        Ok(n)
    }
}

#[test]
fn a_streamed_file_reads_as_the_text_does_and_its_errors_locate_in_the_text() {
    let s = schema();
    let streamed = import_reader(&s, Trickle(APARTMENT.as_bytes())).unwrap();
    assert!(is_isomorphic(&streamed, &import(&s, APARTMENT).unwrap(), true));
    same(&export(&streamed).unwrap(), APARTMENT);
    // Export writes `edges` before `nodes` (sorted keys): the stream keeps the edges until the
    // nodes are read.
    let exported = export(&streamed).unwrap();
    assert!(exported.find("\"edges\"") < exported.find("\"nodes\""));
    assert!(is_isomorphic(&import_reader(&s, Trickle(exported.as_bytes())).unwrap(), &streamed, true));
    // An error found once its value is read: the path now, the line and column from the text.
    let dangling = APARTMENT.replacen("\"target\":8070450532247928850", "\"target\":17", 1);
    let e = import_reader(&s, Trickle(dangling.as_bytes())).unwrap_err();
    assert_eq!((e.position, e.path.as_str()), (None, "$.edges[0].target"));
    assert_eq!(e.clone().locate(&dangling), import(&s, &dangling).unwrap_err());
    assert!(e.locate(&dangling).position.is_some());
    // Syntax errors carry serde_json's line and column at once.
    let e = import_reader(&s, Trickle(&APARTMENT.as_bytes()[..1000])).unwrap_err();
    assert_eq!(e.position, Some((1, 1000)), "{e}");
    let e = import_reader(&s, Trickle(b"{\"nodes\": [], \"edges\": [], \"layer_ids\": [2]} 7")).unwrap_err();
    assert!(e.to_string().contains("text after the scene graph"), "{e}");
}

#[test]
fn the_binary_form_is_refused_naming_the_conversion() {
    let e = import_bytes(&schema(), &[0xdd, 0, 0, 0, 3, 0xa6, b'S', b'P', b'A', b'R', b'K']).unwrap_err().to_string();
    assert!(e.contains("binary form (.sparkdsg)") && e.contains(".save('scene.json')"), "{e}");
    assert_eq!(e.chars().next(), Some('t'), "no position: {e}");
}

#[test]
fn a_moved_object_is_exported_at_its_new_place() {
    let s = schema();
    let mut x = import(&s, APARTMENT).unwrap();
    let (at, place_ob) = (s.ob_by_name("ObjectAt").unwrap(), s.ob_by_name("Place").unwrap());
    let (o24, _) = (x.find_label("O24").unwrap().1, ());
    let fact = x.parts(at).find(|&f| x.subpart(f, s.hom_by_name("at_object").unwrap()) == o24).unwrap();
    let (_, p1559) = x.find_label("p1559").unwrap();
    assert_eq!(x.find_label("p1559").unwrap().0, place_ob);
    x.set_subpart(fact, s.hom_by_name("at_place").unwrap(), p1559);
    let out: Json = serde_json::from_str(&export(&x).unwrap()).unwrap();
    let (o, p) = ((79u64 << 56) + 24, (112u64 << 56) + 1559);
    let edges: Vec<&Json> = out["edges"].as_array().unwrap().iter().filter(|e| e["target"] == json!(o)).collect();
    assert_eq!(edges.len(), 1);
    assert_eq!(edges[0]["source"], json!(p));
    assert_eq!(edges[0]["info"], json!({"type": "EdgeAttributes", "weight": 1.0, "weighted": false}));
}

#[test]
fn ids_that_are_not_symbols_get_names_of_their_own() {
    // id 6 is no symbol; (b'n' << 56) + 6 is `n(6)`: the names must differ.
    let place = |id: u64| {
        json!({"id": id, "layer": 3, "attributes": {"type": "PlaceNodeAttributes", "position": [0.0, 0.0, 0.0],
            "name": "", "semantic_label": 0, "bounding_box": {"type": "INVALID", "world_P_center": [0.0, 0.0, 0.0]}}})
    };
    let doc = json!({"layer_ids": [3], "nodes": [place(6), place((110u64 << 56) + 6)], "edges": []});
    let x = import(&schema(), &doc.to_string()).unwrap();
    let p = x.schema().ob_by_name("Place").unwrap();
    assert_eq!((x.label(p, 0), x.label(p, 1)), (Some("id6"), Some("n6")));
}

#[test]
fn a_scene_written_by_hand_exports_in_the_legacy_form_and_reads_back() {
    let text = format!(
        "{ONTOLOGY}\ninstance hand : SceneGraph {{
  p1 : Place {{ place_id = 8070450532247928833, place_name = \"hall\", place_label = 3, place_x = 1.0, place_y = 2.0,
               place_z = 0.5, place_bbox = \"INVALID\", place_bbox_x = 0.0, place_bbox_y = 0.0, place_bbox_z = 0.0 }}
  cup : Object {{ object_id = 5692549928996306944, object_name = \"cup\", object_label = 5, object_x = 1.0,
                 object_y = 2.0, object_z = 0.9, object_bbox = \"AABB\", object_bbox_x = 1.0, object_bbox_y = 2.0,
                 object_bbox_z = 0.9 }}
  at : ObjectAt {{ at_object = cup, at_place = p1 }}
}}\n"
    );
    let loaded = catplan_lang::load_source("hand.cat", text);
    assert!(loaded.diagnostics.is_empty(), "{}", catplan_lang::render_all(&loaded.sources, &loaded.diagnostics));
    let x = &loaded.module.instance("hand").unwrap().cset;
    let out: Json = serde_json::from_str(&export(x).unwrap()).unwrap();
    assert_eq!(out["layer_ids"], json!([2, 3, 4, 5]));
    assert_eq!(out["nodes"][0]["attributes"]["type"], json!("ObjectNodeAttributes"));
    assert_eq!(out["nodes"][1]["layer"], json!(3));
    assert_eq!(out["edges"][0]["source"], json!(8070450532247928833u64));
    let y = import(&schema(), &out.to_string()).unwrap();
    assert_eq!((count(&y, "Place"), count(&y, "Object"), count(&y, "ObjectAt")), (1, 1, 1));
}
