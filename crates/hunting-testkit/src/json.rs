//! JSON inputs: tree-level mutations of seed documents, written out compact or pretty and
//! sometimes edited further as text.

use std::sync::Arc;

use proptest::prelude::*;
use serde_json::{Map, Number, Value};

use crate::text::{Pick, mutated_text_edits, pick};

/// One step from a node to a child.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Item(usize),
}

/// One edit of a JSON tree; the node is picked among all nodes of the current tree.
#[derive(Debug, Clone)]
enum JsonEdit {
    /// Replace the node by a value.
    Replace(Pick, Value),
    /// Remove the node from its object or array.
    Remove(Pick),
    /// Duplicate an array element in place, or copy an object member under another key.
    Duplicate(Pick, Pick),
    /// Add a member to an object (a key seen in the seeds, or any string).
    Insert(Pick, String, Value),
    /// Change a number: negate, scale by 10^k, nudge by one ulp, or make it an integer.
    Number(Pick, NumberChange),
}

#[derive(Debug, Clone)]
enum NumberChange {
    Negate,
    Scale(i16),
    NextUp,
    Integer(i64),
}

/// Values a field is tried with: the wrong type, empty containers, numbers at the edges of
/// `f64`, `u64` and `i64` (JSON has no NaN or infinity: serde refuses what overflows),
/// special strings and short arrays of numbers.
fn value(keys: Arc<Vec<String>>) -> impl Strategy<Value = Value> {
    let number = prop_oneof![
        proptest::sample::select(
            &[
                0.0,
                -0.0,
                1.0,
                -1.0,
                0.5,
                2.0,
                7.0,
                1e-320,
                f64::MIN_POSITIVE,
                f64::EPSILON,
                1e20,
                f64::MAX,
                f64::MIN,
            ][..]
        ),
        any::<f64>(),
    ]
    .prop_map(|x| Number::from_f64(x).map_or(Value::Null, Value::Number));
    let integer = prop_oneof![
        proptest::sample::select(&[0i64, 1, 2, 3, -1, i64::MIN, i64::MAX][..])
            .prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        Just(Value::from(u64::MAX)),
    ];
    let string = prop_oneof![
        proptest::sample::select(
            &[
                "",
                " ",
                "x",
                "auto",
                "L49",
                "L4",
                "linear",
                "nonlinear",
                "cooperrider",
                "crh2",
                "N/m",
                "N·s/m",
                "m",
                "..",
                "/",
                "a b",
                "é",
                "\u{0}",
                "A",
                "1e5",
            ][..]
        )
        .prop_map(|s| Value::from(s.to_string())),
        proptest::sample::select((*keys).clone()).prop_map(Value::from),
        ".{0,12}".prop_map(Value::from),
    ];
    let small = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::from),
        number,
        integer,
        string,
        Just(Value::Array(Vec::new())),
        Just(Value::Object(Map::new())),
    ];
    prop_oneof![
        6 => small.clone(),
        1 => proptest::collection::vec(small.clone(), 0..12).prop_map(Value::Array),
        1 => proptest::collection::vec(-1e9f64..1e9, 0..100)
            .prop_map(|v| Value::Array(v.into_iter().map(Value::from).collect())),
        1 => proptest::collection::btree_map(
            proptest::sample::select((*keys).clone()),
            small,
            0..4
        )
        .prop_map(|m| Value::Object(m.into_iter().collect())),
    ]
}

fn key(keys: Arc<Vec<String>>) -> impl Strategy<Value = String> {
    prop_oneof![
        4 => proptest::sample::select((*keys).clone()),
        1 => ".{0,10}",
    ]
}

fn json_edit(keys: Arc<Vec<String>>) -> impl Strategy<Value = JsonEdit> {
    prop_oneof![
        3 => (pick(), value(keys.clone())).prop_map(|(p, v)| JsonEdit::Replace(p, v)),
        2 => pick().prop_map(JsonEdit::Remove),
        1 => (pick(), pick()).prop_map(|(p, q)| JsonEdit::Duplicate(p, q)),
        1 => (pick(), key(keys.clone()), value(keys)).prop_map(|(p, k, v)| JsonEdit::Insert(p, k, v)),
        5 => (pick(), prop_oneof![
            Just(NumberChange::Negate),
            (-330i16..330).prop_map(NumberChange::Scale),
            Just(NumberChange::NextUp),
            any::<i64>().prop_map(NumberChange::Integer),
        ]).prop_map(|(p, c)| JsonEdit::Number(p, c)),
    ]
}

/// Paths of every node below the root, depth first.
fn paths(value: &Value) -> Vec<Vec<Step>> {
    fn walk(value: &Value, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
        match value {
            Value::Object(map) => {
                for (k, v) in map {
                    path.push(Step::Key(k.clone()));
                    out.push(path.clone());
                    walk(v, path, out);
                    path.pop();
                }
            }
            Value::Array(items) => {
                for (i, v) in items.iter().enumerate() {
                    path.push(Step::Item(i));
                    out.push(path.clone());
                    walk(v, path, out);
                    path.pop();
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(value, &mut Vec::new(), &mut out);
    out
}

fn node<'v>(root: &'v mut Value, path: &[Step]) -> Option<&'v mut Value> {
    path.iter().try_fold(root, |v, step| match step {
        Step::Key(k) => v.get_mut(k),
        Step::Item(i) => v.get_mut(*i),
    })
}

fn next_up(x: f64) -> f64 {
    if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

fn apply(root: &mut Value, edit: &JsonEdit) {
    let all = paths(root);
    // The root itself is a candidate for replacement (a document that is not an object).
    let pick_path = |p: &Pick| -> Vec<Step> {
        let k = p.of(all.len() + 1);
        if k == all.len() {
            Vec::new()
        } else {
            all[k].clone()
        }
    };
    match edit {
        JsonEdit::Replace(p, v) => {
            if let Some(n) = node(root, &pick_path(p)) {
                *n = v.clone();
            }
        }
        JsonEdit::Remove(p) => {
            let mut path = pick_path(p);
            let Some(last) = path.pop() else { return };
            match (node(root, &path), last) {
                (Some(Value::Object(map)), Step::Key(k)) => {
                    map.remove(&k);
                }
                (Some(Value::Array(items)), Step::Item(i)) => {
                    items.remove(i);
                }
                _ => {}
            }
        }
        JsonEdit::Duplicate(p, q) => {
            let mut path = pick_path(p);
            let Some(last) = path.pop() else { return };
            match (node(root, &path), last) {
                (Some(Value::Object(map)), Step::Key(k)) => {
                    let keys: Vec<String> = map.keys().cloned().collect();
                    let other = keys[q.of(keys.len())].clone();
                    if let Some(v) = map.get(&k).cloned() {
                        map.insert(other, v);
                    }
                }
                (Some(Value::Array(items)), Step::Item(i)) => {
                    let v = items[i].clone();
                    items.insert(i, v);
                }
                _ => {}
            }
        }
        JsonEdit::Insert(p, k, v) => {
            let mut path = pick_path(p);
            // Insert into the picked node if it is an object, else into its parent.
            if !matches!(node(root, &path), Some(Value::Object(_))) {
                path.pop();
            }
            if let Some(Value::Object(map)) = node(root, &path) {
                map.insert(k.clone(), v.clone());
            }
        }
        JsonEdit::Number(p, change) => {
            // The picked node's first number at or below it, if any.
            let start = pick_path(p);
            let numbers: Vec<Vec<Step>> = all
                .iter()
                .filter(|path| path.starts_with(&start))
                .filter(|path| matches!(node_ref(root, path), Some(Value::Number(_))))
                .cloned()
                .collect();
            let Some(path) = numbers.first() else { return };
            let Some(n) = node(root, path) else { return };
            let x = n.as_f64().unwrap_or(0.0);
            let new = match change {
                NumberChange::Negate => -x,
                NumberChange::Scale(k) => x * 10f64.powi(i32::from(*k)),
                NumberChange::NextUp => next_up(x),
                NumberChange::Integer(i) => {
                    *n = Value::from(*i);
                    return;
                }
            };
            *n = Number::from_f64(new).map_or(Value::Null, Value::Number);
        }
    }
}

fn node_ref<'v>(root: &'v Value, path: &[Step]) -> Option<&'v Value> {
    path.iter().try_fold(root, |v, step| match step {
        Step::Key(k) => v.get(k),
        Step::Item(i) => v.get(*i),
    })
}

fn keys_of(value: &Value, out: &mut Vec<String>) {
    match value {
        Value::Object(map) => {
            for (k, v) in map {
                out.push(k.clone());
                keys_of(v, out);
            }
        }
        Value::Array(items) => items.iter().for_each(|v| keys_of(v, out)),
        _ => {}
    }
}

/// Mutations of the JSON `seeds` (valid documents of the format): one to six tree edits
/// (a node replaced by a value of another type or an edge value, removed, duplicated, a
/// member added under a key seen elsewhere in the seeds, a number negated, scaled, nudged
/// or made an integer), written compact or pretty; one input in four then gets up to
/// three text edits as well (duplicate keys, broken syntax, truncation).
pub fn mutated_json(
    seeds: Vec<Value>,
    dictionary: &'static [&'static str],
) -> impl Strategy<Value = String> {
    assert!(!seeds.is_empty(), "mutated_json needs a seed");
    let mut keys = Vec::new();
    for s in &seeds {
        keys_of(s, &mut keys);
    }
    keys.extend(dictionary.iter().map(|d| d.to_string()));
    keys.sort();
    keys.dedup();
    if keys.is_empty() {
        keys.push("x".to_string());
    }
    let keys = Arc::new(keys);
    let seeds = Arc::new(seeds);
    (
        pick(),
        proptest::collection::vec(json_edit(keys), 1..6),
        any::<bool>(),
        prop_oneof![
            3 => Just(Vec::new()),
            1 => proptest::collection::vec(mutated_text_edits(dictionary), 1..4),
        ],
    )
        .prop_map(move |(seed, edits, pretty, text_edits)| {
            let mut doc = seeds[seed.of(seeds.len())].clone();
            for e in &edits {
                apply(&mut doc, e);
            }
            let text = if pretty {
                serde_json::to_string_pretty(&doc)
            } else {
                serde_json::to_string(&doc)
            }
            .expect("a serde_json::Value always serialises");
            crate::text::apply_edits(&text, &text_edits)
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn edits_reach_nested_nodes() {
        let seed = json!({"a": [1.0, {"b": 2.0}], "c": "x"});
        // Paths in depth-first order: a, a[0], a[1], a[1].b, c.
        assert_eq!(paths(&seed).len(), 5);
        let mut doc = seed.clone();
        // Pick 3 of 6 (5 paths + the root) is a[1].b.
        apply(&mut doc, &JsonEdit::Remove(Pick::nth(3, 6)));
        assert_eq!(doc, json!({"a": [1.0, {}], "c": "x"}));
        let mut doc = seed;
        apply(
            &mut doc,
            &JsonEdit::Number(Pick::nth(2, 6), NumberChange::Negate),
        );
        assert_eq!(doc, json!({"a": [1.0, {"b": -2.0}], "c": "x"}));
    }
}
