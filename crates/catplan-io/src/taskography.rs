//! Taskography rearrangement and courier problems (v2, v3 with bag slots; Agia et al., CoRL 2021)
//! as instances of the ontology `examples/taskography/taskography.cat` ([`ONTOLOGY`]):
//! [`import_problem`] reads a problem's PDDL text and writes its start state and goal as `.cat`
//! text over the schema [`SCHEMA`].

use crate::pddl::names::{cat_ident, Names};
use catplan_pddl::{parse_problem, Atom, Condition, InitElement, LineIndex, Name, Span, Term, Type};
use std::collections::{HashMap, HashSet};
use std::fmt::Write;
use thiserror::Error;

/// The shipped ontology, `examples/taskography/taskography.cat`: the schema and its rules (the domain's ten actions).
pub const ONTOLOGY: &str = include_str!("../../../examples/taskography/taskography.cat");

/// The name of the ontology's schema.
pub const SCHEMA: &str = "Taskography";

/// The ontology's rules, named as the PDDL domain's actions (a `_near` rule is its action
/// for an item at another location of the receptacle's place).
pub const RULES: [&str; 12] = [
    "gotoroom",
    "gotoplace",
    "gotolocation",
    "openreceptacle",
    "closereceptacle",
    "pickupitemnoreceptacle",
    "pickupiteminreceptacle",
    "pickupiteminreceptacle_near",
    "pickupiteminopeningreceptacle",
    "pickupiteminopeningreceptacle_near",
    "putiteminreceptacle",
    "putiteminopeningreceptacle",
];

/// The rules of courier problems (v3, with bag slots), besides [`RULES`].
pub const BAG_RULES: [&str; 6] = [
    "stowinbagoneslot",
    "retrievefrombagoneslot",
    "stowinbagtwoslot",
    "retrievefrombagtwoslot",
    "stowinbagthreeslot",
    "retrievefrombagthreeslot",
];

/// Each rule's kept generators in the order of its PDDL action's parameters.
const PDDL_PARAMETERS: [(&str, &[&str]); 16] = [
    ("gotoroom", &["a", "rs", "re", "ps", "pe", "ls", "le"]),
    ("gotoplace", &["a", "ps", "pe", "ls", "le", "r"]),
    ("gotolocation", &["a", "ls", "le", "p"]),
    ("openreceptacle", &["a", "r", "l"]),
    ("closereceptacle", &["a", "r", "l"]),
    ("pickupitemnoreceptacle", &["a", "i", "l"]),
    ("pickupiteminreceptacle", &["a", "i", "r", "l"]),
    ("pickupiteminopeningreceptacle", &["a", "i", "r", "l"]),
    ("putiteminreceptacle", &["a", "i", "r", "l"]),
    ("putiteminopeningreceptacle", &["a", "i", "r", "l"]),
    ("stowinbagoneslot", &["a", "i", "s"]),
    ("retrievefrombagoneslot", &["a", "i", "s"]),
    ("stowinbagtwoslot", &["a", "i", "s1", "s2"]),
    ("retrievefrombagtwoslot", &["a", "i", "s1", "s2"]),
    ("stowinbagthreeslot", &["a", "i", "s1", "s2", "s3"]),
    ("retrievefrombagthreeslot", &["a", "i", "s1", "s2", "s3"]),
];

/// The PDDL action `(gotoroom robot room6 ...)` of one plan step: a rule of the ontology and
/// what its generators matched (the import keeps the benchmark's object names, so they are
/// the PDDL objects). `None` for a rule that is not one of [`RULES`] or a missing generator.
pub fn pddl_action(rule: &str, binding: &[(&str, &str)]) -> Option<String> {
    let action = rule.strip_suffix("_near").unwrap_or(rule);
    let (_, params) = PDDL_PARAMETERS.iter().find(|p| p.0 == action)?;
    let mut text = format!("({action}");
    for param in params.iter() {
        let (_, value) = binding.iter().find(|b| b.0 == *param)?;
        text.push(' ');
        text.push_str(value);
    }
    text.push(')');
    Some(text)
}

/// A Taskography problem file that cannot be imported: what is wrong, at which line and column.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
#[error("{line}:{column}: {message}")]
pub struct TaskographyError {
    /// What is wrong.
    pub message: String,
    /// The 1-based line of the mistake.
    pub line: usize,
    /// The 1-based column (in characters) of the mistake.
    pub column: usize,
}

/// The object types of the domain, in the order the instance declares them.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Kind {
    Room,
    Place,
    Location,
    Receptacle,
    Item,
    Agent,
    Bagslot,
}

const KINDS: [(Kind, &str, &str); 7] = [
    (Kind::Room, "room", "Room"),
    (Kind::Place, "place", "Place"),
    (Kind::Location, "location", "Location"),
    (Kind::Receptacle, "receptacle", "Receptacle"),
    (Kind::Item, "item", "Item"),
    (Kind::Agent, "agent", "Agent"),
    (Kind::Bagslot, "bagslot", "Bagslot"),
];

/// What a PDDL predicate becomes in the ontology.
#[derive(Clone, Copy, Debug)]
enum Role {
    /// A relation element of object `ob`, one leg a PDDL argument.
    Relation(&'static str, &'static [&'static str]),
    /// A part-of morphism from the first argument to the second (one per child).
    Part(&'static str),
    /// A fact the ontology derives from others (or the duplicate of another): not stored.
    Derived,
}

use Kind::*;

/// The domain's predicates: name, argument types, and what each becomes.
const PREDICATES: [(&str, &[Kind], Role); 21] = [
    ("inroom", &[Agent, Room], Role::Derived),
    ("inplace", &[Agent, Place], Role::Derived),
    ("atlocation", &[Agent, Location], Role::Relation("AgentAt", &["agent", "agent_location"])),
    ("receptacleatlocation", &[Receptacle, Location], Role::Part("receptacle_location")),
    ("itematlocation", &[Item, Location], Role::Relation("ItemAt", &["at_item", "at_location"])),
    ("placeinroom", &[Place, Room], Role::Part("place_room")),
    ("locationinplace", &[Location, Place], Role::Part("location_place")),
    ("roomplace", &[Place, Room], Role::Relation("Entry", &["entry_place", "entry_room"])),
    ("placelocation", &[Location, Place], Role::Relation("Arrival", &["arrival_location", "arrival_place"])),
    ("roomsconnected", &[Room, Room], Role::Relation("RoomLink", &["link_from", "link_to"])),
    ("inreceptacle", &[Item, Receptacle], Role::Relation("ItemIn", &["in_item", "in_receptacle"])),
    ("inanyreceptacle", &[Item], Role::Relation("Stowed", &["stowed"])),
    ("holds", &[Agent, Item], Role::Relation("Holds", &["holder", "held"])),
    ("holdsany", &[Agent], Role::Relation("HandFull", &["hand_full"])),
    ("receptacleopeningtype", &[Receptacle], Role::Relation("Openable", &["openable"])),
    ("receptacleopened", &[Receptacle], Role::Relation("Opened", &["opened"])),
    ("inslot", &[Item, Bagslot], Role::Relation("InSlot", &["slot_item", "slot"])),
    ("slotholdsany", &[Bagslot], Role::Relation("SlotFull", &["slot_full"])),
    ("smallitem", &[Item], Role::Relation("SmallItem", &["small"])),
    ("mediumitem", &[Item], Role::Relation("MediumItem", &["medium"])),
    ("largeitem", &[Item], Role::Relation("LargeItem", &["large"])),
];

/// The predicates a goal may use: those whose facts the actions change.
const GOAL_PREDICATES: [&str; 6] =
    ["atlocation", "itematlocation", "inreceptacle", "holds", "receptacleopened", "inslot"];

/// The `.cat` text of a Taskography v2 or v3 problem: the instance `start` (its objects, part-of
/// links and facts) and a problem named after the PDDL one, with its goal and all the rules.
/// The text imports nothing: put the ontology ([`ONTOLOGY`]) before it or `import` it.
pub fn import_problem(src: &str) -> Result<String, TaskographyError> {
    let index = LineIndex::new(src);
    let at = |span: Span, message: String| {
        let p = index.line_col(span.start);
        TaskographyError { message, line: p.line, column: p.column }
    };
    let problem =
        parse_problem(src).map_err(|e| TaskographyError { message: e.message, line: e.line, column: e.column })?;
    let mut scene = Scene::new(&problem.objects, &at)?;
    for element in &problem.init {
        match element {
            InitElement::Atom(atom) => scene.fact(atom, &at)?,
            InitElement::Not { .. } => {} // the closed world says so already
            InitElement::FunctionValue { span, .. } => {
                return Err(at(*span, "a Taskography problem has no functions".into()))
            }
            InitElement::Unsupported(u) => {
                return Err(at(u.span, format!("{} is not supported", u.kind.description())))
            }
        }
    }
    let goal = match &problem.goal {
        Some(g) => scene.goal(g, &at)?,
        None => return Err(at(problem.span, "the problem has no goal".into())),
    };
    let mut text = scene.instance(&at)?;
    scene.items_near_their_receptacles(&at)?;
    scene.some_facts_match(&at)?;
    let name = cat_ident(problem.name.original());
    let mut rules = RULES.to_vec();
    if scene.order.iter().any(|o| o.1 == Kind::Bagslot) {
        rules.extend(BAG_RULES);
    }
    let _ = writeln!(
        text,
        "\nproblem {name} : {SCHEMA} {{\n  init start\n  rules {}\n  named\n  goal {{",
        rules.join(", ")
    );
    text.push_str(&goal);
    text.push_str("  }\n}\n");
    Ok(text)
}

type At<'a> = dyn Fn(Span, String) -> TaskographyError + 'a;

/// The objects of a problem and the facts read so far.
struct Scene {
    /// Each object's `.cat` name and type, by lowercase PDDL name.
    objects: HashMap<String, (String, Kind)>,
    /// The objects' `.cat` names in file order, with their types and where they are declared.
    order: Vec<(String, Kind, Span)>,
    /// The part-of parent of each child, by morphism and the child's `.cat` name.
    parts: HashMap<(&'static str, String), String>,
    /// The relation elements: object, legs and the legs' values, in file order, no repeats.
    relations: Vec<(&'static str, &'static [&'static str], Vec<String>)>,
    seen: HashSet<(&'static str, Vec<String>)>,
}

impl Scene {
    fn new(objects: &[catplan_pddl::TypedName], at: &At<'_>) -> Result<Scene, TaskographyError> {
        let mut scene = Scene {
            objects: HashMap::new(),
            order: Vec::new(),
            parts: HashMap::new(),
            relations: Vec::new(),
            seen: HashSet::new(),
        };
        let mut names = Names::new();
        for o in objects {
            let kind = match &o.ty {
                Type::Name(t) => KINDS.iter().find(|k| k.1 == t.as_str()).map(|k| k.0),
                Type::Either { .. } => None,
            }
            .ok_or_else(|| {
                at(
                    o.name.span(),
                    format!(
                        "`{}`: the type of an object is one of agent, room, place, location, receptacle, item, bagslot",
                        o.name
                    ),
                )
            })?;
            if scene.objects.contains_key(o.name.as_str()) {
                return Err(at(o.name.span(), format!("object `{}` is declared twice", o.name)));
            }
            let ident = names.fresh(&cat_ident(o.name.original()));
            scene.objects.insert(o.name.as_str().to_string(), (ident.clone(), kind));
            scene.order.push((ident, kind, o.name.span()));
        }
        Ok(scene)
    }

    /// The `.cat` names of an atom's arguments, checked against the predicate's types.
    fn args(&self, atom: &Atom, kinds: &[Kind], at: &At<'_>) -> Result<Vec<String>, TaskographyError> {
        if atom.args.len() != kinds.len() {
            return Err(at(
                atom.span,
                format!("`{}` takes {} arguments, not {}", atom.predicate, kinds.len(), atom.args.len()),
            ));
        }
        atom.args
            .iter()
            .zip(kinds)
            .map(|(term, &kind)| {
                let name: &Name = match term {
                    Term::Name(n) => n,
                    Term::Variable(v) => {
                        return Err(at(v.span(), format!("`?{v}`: a fact names objects, not variables")))
                    }
                };
                match self.objects.get(name.as_str()) {
                    Some((ident, k)) if *k == kind => Ok(ident.clone()),
                    Some(_) => Err(at(
                        name.span(),
                        format!("`{name}` is not a {} (argument of `{}`)", kind_word(kind), atom.predicate),
                    )),
                    None => Err(at(name.span(), format!("`{name}` is not a declared object"))),
                }
            })
            .collect()
    }

    fn predicate(atom: &Atom, at: &At<'_>) -> Result<(&'static [Kind], Role), TaskographyError> {
        PREDICATES.iter().find(|p| p.0 == atom.predicate.as_str()).map(|p| (p.1, p.2)).ok_or_else(|| {
            at(atom.predicate.span(), format!("`{}` is not a predicate of Taskography v2 or v3", atom.predicate))
        })
    }

    /// Records one fact of the initial state.
    fn fact(&mut self, atom: &Atom, at: &At<'_>) -> Result<(), TaskographyError> {
        let (kinds, role) = Scene::predicate(atom, at)?;
        let args = self.args(atom, kinds, at)?;
        match role {
            Role::Derived => {}
            Role::Part(hom) => {
                let [child, parent] = [args[0].clone(), args[1].clone()];
                match self.parts.insert((hom, child.clone()), parent.clone()) {
                    Some(old) if old != parent => {
                        return Err(at(
                            atom.span,
                            format!(
                                "`{}` puts `{child}` in `{parent}` as well as in `{old}`: it is part of one",
                                atom.predicate
                            ),
                        ))
                    }
                    _ => {}
                }
            }
            Role::Relation(ob, legs) => {
                if self.seen.insert((ob, args.clone())) {
                    self.relations.push((ob, legs, args));
                }
            }
        }
        Ok(())
    }

    /// Checks that each item in a receptacle is at a location of the receptacle's place (the
    /// ontology's pick-up rules cover no other case).
    fn items_near_their_receptacles(&self, at: &At<'_>) -> Result<(), TaskographyError> {
        let located: HashMap<&str, &str> =
            self.relations.iter().filter(|r| r.0 == "ItemAt").map(|r| (r.2[0].as_str(), r.2[1].as_str())).collect();
        let place = |location: &str| self.parts.get(&("location_place", location.to_string())).cloned();
        for (_, _, args) in self.relations.iter().filter(|r| r.0 == "ItemIn") {
            let (item, receptacle) = (&args[0], &args[1]);
            let spot = self.parts.get(&("receptacle_location", receptacle.clone())).and_then(|l| place(l));
            let here = located.get(item.as_str()).and_then(|l| place(l));
            if here.is_none() || here != spot {
                let span = self.order.iter().find(|o| &o.0 == item).map_or(Span::default(), |o| o.2);
                return Err(at(span, format!("`{item}` is in `{receptacle}` but not at a location of its place")));
            }
        }
        Ok(())
    }

    /// Checks that `holdsany`, `inanyreceptacle` and `slotholdsany` say exactly "some `holds` /
    /// `inreceptacle` / `inslot` fact exists" (the ontology's rules keep `HandFull`, `Stowed`
    /// and `SlotFull` so).
    fn some_facts_match(&self, at: &At<'_>) -> Result<(), TaskographyError> {
        // (flag, facts, the facts' leg the flag is about, PDDL names)
        for (one, some, leg, pddl_one, pddl_some) in [
            ("HandFull", "Holds", 0, "holdsany", "holds"),
            ("Stowed", "ItemIn", 0, "inanyreceptacle", "inreceptacle"),
            ("SlotFull", "InSlot", 1, "slotholdsany", "inslot"),
        ] {
            let of = |ob: &str, leg: usize| -> HashSet<&str> {
                self.relations.iter().filter(|r| r.0 == ob).map(|r| r.2[leg].as_str()).collect()
            };
            let (flags, facts) = (of(one, 0), of(some, leg));
            let odd = self.order.iter().find(|o| flags.contains(o.0.as_str()) != facts.contains(o.0.as_str()));
            if let Some((name, _, span)) = odd {
                let (has, lacks) =
                    if flags.contains(name.as_str()) { (pddl_one, pddl_some) } else { (pddl_some, pddl_one) };
                return Err(at(
                    *span,
                    format!("`{name}` has a `{has}` fact but no `{lacks}` fact: the two go together"),
                ));
            }
        }
        Ok(())
    }

    /// The goal's generators, one a line: a conjunction of facts the actions change.
    fn goal(&self, goal: &Condition, at: &At<'_>) -> Result<String, TaskographyError> {
        let mut atoms = Vec::new();
        let mut stack = vec![goal];
        while let Some(c) = stack.pop() {
            match c {
                Condition::And { parts, .. } => stack.extend(parts.iter().rev()),
                Condition::Atom(a) => atoms.push(a),
                other => return Err(at(other.span(), "a Taskography goal is a conjunction of facts".into())),
            }
        }
        let mut text = String::new();
        for (k, atom) in atoms.into_iter().enumerate() {
            let (kinds, role) = Scene::predicate(atom, at)?;
            let (Role::Relation(ob, legs), true) = (role, GOAL_PREDICATES.contains(&atom.predicate.as_str())) else {
                return Err(at(
                    atom.span,
                    format!("`{}` in a goal: a goal names {}", atom.predicate, GOAL_PREDICATES.join(", ")),
                ));
            };
            let args = self.args(atom, kinds, at)?;
            let _ = writeln!(text, "    g{} : {ob} {{ {} }}", k + 1, legs_text(legs, &args, "@"));
        }
        Ok(text)
    }

    /// The instance `start`: the objects with their part-of links and classes, then the facts.
    fn instance(&self, at: &At<'_>) -> Result<String, TaskographyError> {
        let mut text = format!("instance start : {SCHEMA} {{\n");
        for &(kind, _, ob) in &KINDS {
            for (ident, _, span) in self.order.iter().filter(|o| o.1 == kind) {
                let fields = self.fields(ident, kind, *span, at)?;
                let _ = writeln!(
                    text,
                    "  {ident} : {ob}{}",
                    if fields.is_empty() { String::new() } else { format!(" {{ {fields} }}") }
                );
            }
        }
        let mut names = Names::new();
        self.order.iter().for_each(|o| names.reserve(&o.0));
        for (ob, legs, args) in &self.relations {
            let name = names.fresh(&ob.to_lowercase());
            let _ = writeln!(text, "  {name} : {ob} {{ {} }}", legs_text(legs, args, ""));
        }
        text.push_str("}\n");
        Ok(text)
    }

    /// An object's part-of links and class attributes, as `hom = value, ...`.
    fn fields(&self, ident: &str, kind: Kind, span: Span, at: &At<'_>) -> Result<String, TaskographyError> {
        let part = |hom: &'static str, what: &str| {
            self.parts
                .get(&(hom, ident.to_string()))
                .map(|parent| format!("{hom} = {parent}"))
                .ok_or_else(|| at(span, format!("`{ident}` is in no {what} (no fact puts it in one)")))
        };
        Ok(match kind {
            Place => part("place_room", "room")?,
            Location => part("location_place", "place")?,
            Receptacle => {
                let class = class_of(ident, "receptacle");
                format!("{}, receptacle_class = {}", part("receptacle_location", "location")?, quoted(class))
            }
            Item => {
                let rest = class_of(ident, "item");
                let (class, size) = match rest.rsplit_once('_') {
                    Some((c, s)) if s.ends_with("item") => (c, s),
                    _ => (rest, ""),
                };
                format!("item_class = {}, item_size = {}", quoted(class), quoted(size))
            }
            Room | Agent | Bagslot => String::new(),
        })
    }
}

/// `leg = value, ...`, each value prefixed (`@` pins a goal's generator to the start's element).
fn legs_text(legs: &[&str], args: &[String], prefix: &str) -> String {
    legs.iter().zip(args).map(|(leg, a)| format!("{leg} = {prefix}{a}")).collect::<Vec<_>>().join(", ")
}

/// The class a benchmark's name spells after its kind and number: `receptacle12_chair` is a
/// `chair`, `item38_potted_plant_largeitem` a `potted_plant_largeitem`.
fn class_of<'a>(name: &'a str, kind: &str) -> &'a str {
    let rest = name.strip_prefix(kind).unwrap_or(name);
    let rest = rest.trim_start_matches(|c: char| c.is_ascii_digit());
    rest.strip_prefix('_').unwrap_or(rest)
}

fn quoted(s: &str) -> String {
    format!("{s:?}")
}

fn kind_word(kind: Kind) -> &'static str {
    KINDS.iter().find(|k| k.0 == kind).map_or("", |k| k.1)
}
