//! Compaction: which accessors and bufferViews the replaced samplers free, and the rewrite of
//! every index that points at a kept object.
//!
//! References followed: accessors in `meshes[].primitives[].attributes / indices /
//! targets[]`, `skins[].inverseBindMatrices`, `animations[].samplers[].input / output` and
//! `nodes[].extensions.EXT_mesh_gpu_instancing.attributes`; bufferViews in
//! `accessors[].bufferView`, `accessors[].sparse.indices / values.bufferView`,
//! `images[].bufferView`, `meshes[].primitives[].extensions.KHR_draco_mesh_compression
//! .bufferView` (draco's own `attributes` are attribute ids, not accessor indices) and
//! `extensions.EXT_structural_metadata.propertyTables[].properties.*.values / arrayOffsets /
//! stringOffsets`.
//!
//! Only objects referenced *solely* by replaced samplers are removed; anything else (also
//! objects the input already left unreferenced) is kept. Kept objects keep their relative
//! order, so the result depends only on the input.
//!
//! An extension the writer does not know may hold accessor or bufferView indices it cannot
//! see. When one may — an extension object of a name that is neither followed here nor
//! known to hold no such index (`source`'s pass-through list, [`INDEX_FREE`]), with a
//! non-negative integer anywhere inside — nothing is removed, so no index changes under it
//! ([`Plan::held`] says what was kept and why). An unknown extension of strings, floats and
//! booleans only cannot hold an index and does not stop compaction.

use std::collections::BTreeSet;

use serde_json::Value;

use crate::error::{Code, Error, Result};
use crate::io::json::index_of;
use crate::io::source;

/// Extensions whose references the visitors below follow. (The meshopt pair, which the
/// writer re-points itself, is `super::storage::MESHOPT`.)
const FOLLOWED: &[&str] = &[
    "EXT_mesh_gpu_instancing",
    "EXT_structural_metadata",
    "KHR_draco_mesh_compression",
];

/// Extensions besides `source`'s pass-through list whose integers index other things than
/// accessors and bufferViews (nodes, materials, images, shapes, feature-ID sets, property
/// tables), so compaction cannot break them.
const INDEX_FREE: &[&str] = &[
    "EXT_instance_features",
    "EXT_mesh_features",
    "KHR_implicit_shapes",
    "KHR_physics_rigid_bodies",
    "MSFT_lod",
    "MSFT_texture_dds",
];

/// A replaced sampler: `(animation, sampler)`.
pub(crate) type SamplerId = (usize, usize);

/// Old index → new index (`None` = removed) for accessors and bufferViews.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Plan {
    /// `accessors[i]`'s new index.
    pub accessors: Vec<Option<usize>>,
    /// `bufferViews[i]`'s new index.
    pub views: Vec<Option<usize>>,
    /// Set when an opaque extension kept objects the replaced samplers freed.
    pub held: Option<Held>,
}

/// An extension object whose references the writer cannot read: its name and its place
/// (`nodes[3].extensions.VENDOR_x`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Opaque {
    /// The extension's name.
    pub name: String,
    /// Where its object is.
    pub place: String,
}

/// What compaction left in place because of an [`Opaque`] extension.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Held {
    /// The first opaque extension object, in document order.
    pub by: Opaque,
    /// Accessors only replaced samplers used, kept.
    pub accessors: usize,
    /// BufferViews only those accessors used, kept.
    pub views: usize,
}

/// The first extension object, in document order, that may hold indices the writer does
/// not follow: its name is in none of [`FOLLOWED`], `super::storage::MESHOPT`, [`INDEX_FREE`] and
/// the loader's pass-through list, and it holds a non-negative integer somewhere. `extras`
/// are application data, not extensions, and are not searched.
pub(crate) fn opaque_extension(doc: &Value) -> Option<Opaque> {
    fn holds_integer(v: &Value) -> bool {
        match v {
            Value::Number(n) => n.is_u64(),
            Value::Array(a) => a.iter().any(holds_integer),
            Value::Object(o) => o.values().any(holds_integer),
            _ => false,
        }
    }
    /// A step of the path from the root: an object key or an array index.
    enum Step<'a> {
        Key(&'a str),
        Index(usize),
    }
    /// `a.b[2].c`: built only for the answer, so the walk allocates nothing.
    fn place(path: &[Step<'_>]) -> String {
        let mut out = String::new();
        for step in path {
            match step {
                Step::Key(k) if out.is_empty() => out.push_str(k),
                Step::Key(k) => {
                    out.push('.');
                    out.push_str(k);
                }
                Step::Index(i) => out.push_str(&format!("[{i}]")),
            }
        }
        out
    }
    fn walk<'a>(v: &'a Value, path: &mut Vec<Step<'a>>) -> Option<Opaque> {
        match v {
            Value::Object(o) => o.iter().find_map(|(k, x)| {
                path.push(Step::Key(k));
                let found = match (k.as_str(), x) {
                    ("extras", _) => None,
                    ("extensions", Value::Object(exts)) => exts.iter().find_map(|(name, e)| {
                        path.push(Step::Key(name));
                        let n = name.as_str();
                        let known = FOLLOWED.contains(&n)
                            || super::storage::MESHOPT.contains(&n)
                            || INDEX_FREE.contains(&n)
                            || source::known_pass_through(n);
                        let found = if !known && holds_integer(e) {
                            Some(Opaque {
                                name: name.clone(),
                                place: place(path),
                            })
                        } else {
                            walk(e, path)
                        };
                        path.pop();
                        found
                    }),
                    _ => walk(x, path),
                };
                path.pop();
                found
            }),
            Value::Array(a) => a.iter().enumerate().find_map(|(i, x)| {
                path.push(Step::Index(i));
                let found = walk(x, path);
                path.pop();
                found
            }),
            _ => None,
        }
    }
    walk(doc, &mut Vec::new())
}

/// The length of the top-level array `key` (0 when absent).
pub(crate) fn array_len(doc: &Value, key: &str) -> usize {
    doc.get(key).and_then(Value::as_array).map_or(0, Vec::len)
}

/// Call `f(value, place, replaced)` for every accessor reference in the document;
/// `replaced` is true for the `input`/`output` of a sampler in `replaced`.
pub(crate) fn visit_accessor_refs(
    doc: &mut Value,
    replaced: &BTreeSet<SamplerId>,
    f: &mut dyn FnMut(&mut Value, &str, bool) -> Result<()>,
) -> Result<()> {
    if let Some(meshes) = doc.get_mut("meshes").and_then(Value::as_array_mut) {
        for (m, mesh) in meshes.iter_mut().enumerate() {
            let Some(prims) = mesh.get_mut("primitives").and_then(Value::as_array_mut) else {
                continue;
            };
            for (p, prim) in prims.iter_mut().enumerate() {
                let base = format!("meshes[{m}].primitives[{p}]");
                if let Some(attrs) = prim.get_mut("attributes").and_then(Value::as_object_mut) {
                    for (k, v) in attrs.iter_mut() {
                        f(v, &format!("{base}.attributes.{k}"), false)?;
                    }
                }
                if let Some(v) = prim.get_mut("indices") {
                    f(v, &format!("{base}.indices"), false)?;
                }
                if let Some(targets) = prim.get_mut("targets").and_then(Value::as_array_mut) {
                    for (t, target) in targets.iter_mut().enumerate() {
                        if let Some(target) = target.as_object_mut() {
                            for (k, v) in target.iter_mut() {
                                f(v, &format!("{base}.targets[{t}].{k}"), false)?;
                            }
                        }
                    }
                }
            }
        }
    }
    if let Some(skins) = doc.get_mut("skins").and_then(Value::as_array_mut) {
        for (s, skin) in skins.iter_mut().enumerate() {
            if let Some(v) = skin.get_mut("inverseBindMatrices") {
                f(v, &format!("skins[{s}].inverseBindMatrices"), false)?;
            }
        }
    }
    if let Some(nodes) = doc.get_mut("nodes").and_then(Value::as_array_mut) {
        for (n, node) in nodes.iter_mut().enumerate() {
            let attrs = node
                .get_mut("extensions")
                .and_then(|e| e.get_mut("EXT_mesh_gpu_instancing"))
                .and_then(|e| e.get_mut("attributes"))
                .and_then(Value::as_object_mut);
            if let Some(attrs) = attrs {
                for (k, v) in attrs.iter_mut() {
                    let place =
                        format!("nodes[{n}].extensions.EXT_mesh_gpu_instancing.attributes.{k}");
                    f(v, &place, false)?;
                }
            }
        }
    }
    if let Some(anims) = doc.get_mut("animations").and_then(Value::as_array_mut) {
        for (a, anim) in anims.iter_mut().enumerate() {
            let Some(samplers) = anim.get_mut("samplers").and_then(Value::as_array_mut) else {
                continue;
            };
            for (s, sampler) in samplers.iter_mut().enumerate() {
                let is_replaced = replaced.contains(&(a, s));
                for key in ["input", "output"] {
                    if let Some(v) = sampler.get_mut(key) {
                        f(
                            v,
                            &format!("animations[{a}].samplers[{s}].{key}"),
                            is_replaced,
                        )?;
                    }
                }
            }
        }
    }
    Ok(())
}

/// The callback of [`visit_view_refs`]: `(value, place, owning accessor)`.
pub(crate) type ViewRefFn<'a> = dyn FnMut(&mut Value, &str, Option<usize>) -> Result<()> + 'a;

/// Call `f(value, place, owner)` for every bufferView reference in the document; `owner` is
/// the accessor holding the reference, if an accessor does.
pub(crate) fn visit_view_refs(doc: &mut Value, f: &mut ViewRefFn<'_>) -> Result<()> {
    if let Some(accessors) = doc.get_mut("accessors").and_then(Value::as_array_mut) {
        for (i, acc) in accessors.iter_mut().enumerate() {
            if let Some(v) = acc.get_mut("bufferView") {
                f(v, &format!("accessors[{i}].bufferView"), Some(i))?;
            }
            if let Some(sparse) = acc.get_mut("sparse") {
                for key in ["indices", "values"] {
                    if let Some(v) = sparse.get_mut(key).and_then(|s| s.get_mut("bufferView")) {
                        f(
                            v,
                            &format!("accessors[{i}].sparse.{key}.bufferView"),
                            Some(i),
                        )?;
                    }
                }
            }
        }
    }
    if let Some(images) = doc.get_mut("images").and_then(Value::as_array_mut) {
        for (i, image) in images.iter_mut().enumerate() {
            if let Some(v) = image.get_mut("bufferView") {
                f(v, &format!("images[{i}].bufferView"), None)?;
            }
        }
    }
    if let Some(meshes) = doc.get_mut("meshes").and_then(Value::as_array_mut) {
        for (m, mesh) in meshes.iter_mut().enumerate() {
            let Some(prims) = mesh.get_mut("primitives").and_then(Value::as_array_mut) else {
                continue;
            };
            for (p, prim) in prims.iter_mut().enumerate() {
                let v = prim
                    .get_mut("extensions")
                    .and_then(|e| e.get_mut("KHR_draco_mesh_compression"))
                    .and_then(|e| e.get_mut("bufferView"));
                if let Some(v) = v {
                    let place = format!(
                        "meshes[{m}].primitives[{p}].extensions.KHR_draco_mesh_compression.bufferView"
                    );
                    f(v, &place, None)?;
                }
            }
        }
    }
    let tables = doc
        .get_mut("extensions")
        .and_then(|e| e.get_mut("EXT_structural_metadata"))
        .and_then(|e| e.get_mut("propertyTables"))
        .and_then(Value::as_array_mut);
    for (t, table) in tables.into_iter().flatten().enumerate() {
        let Some(props) = table.get_mut("properties").and_then(Value::as_object_mut) else {
            continue;
        };
        for (name, prop) in props.iter_mut() {
            for key in ["values", "arrayOffsets", "stringOffsets"] {
                if let Some(v) = prop.get_mut(key) {
                    let place = format!(
                        "extensions.EXT_structural_metadata.propertyTables[{t}].properties.{name}.{key}"
                    );
                    f(v, &place, None)?;
                }
            }
        }
    }
    Ok(())
}

/// Old → new indices after removing the flagged entries, order kept.
fn renumber(removed: &[bool]) -> Vec<Option<usize>> {
    let mut next = 0;
    removed
        .iter()
        .map(|&r| {
            if r {
                None
            } else {
                next += 1;
                Some(next - 1)
            }
        })
        .collect()
}

/// Decide what the replaced samplers free, checking every kept reference on the way.
pub(crate) fn plan(doc: &mut Value, replaced: &BTreeSet<SamplerId>) -> Result<Plan> {
    let n_acc = array_len(doc, "accessors");
    let n_views = array_len(doc, "bufferViews");

    let mut acc_other = vec![false; n_acc];
    let mut acc_replaced = vec![false; n_acc];
    visit_accessor_refs(doc, replaced, &mut |v, place, is_replaced| {
        if is_replaced {
            // The old storage of a replaced sampler: never read again, so an odd value here
            // frees nothing rather than failing the write.
            if let Some(flag) = v
                .as_u64()
                .and_then(|i| usize::try_from(i).ok())
                .and_then(|i| acc_replaced.get_mut(i))
            {
                *flag = true;
            }
        } else {
            let i = index_of(v, place, "accessor", n_acc)?;
            if let Some(flag) = acc_other.get_mut(i) {
                *flag = true;
            }
        }
        Ok(())
    })?;
    let mut acc_removed: Vec<bool> = acc_replaced
        .iter()
        .zip(&acc_other)
        .map(|(&r, &o)| r && !o)
        .collect();

    let mut view_other = vec![false; n_views];
    let mut view_replaced = vec![false; n_views];
    visit_view_refs(doc, &mut |v, place, owner| {
        let freed = owner.is_some_and(|i| acc_removed.get(i).copied().unwrap_or(false));
        if freed {
            if let Some(flag) = v
                .as_u64()
                .and_then(|i| usize::try_from(i).ok())
                .and_then(|i| view_replaced.get_mut(i))
            {
                *flag = true;
            }
        } else {
            let i = index_of(v, place, "bufferView", n_views)?;
            if let Some(flag) = view_other.get_mut(i) {
                *flag = true;
            }
        }
        Ok(())
    })?;
    let mut view_removed: Vec<bool> = view_replaced
        .iter()
        .zip(&view_other)
        .map(|(&r, &o)| r && !o)
        .collect();

    let count = |v: &[bool]| v.iter().filter(|&&r| r).count();
    let (accessors, views) = (count(&acc_removed), count(&view_removed));
    let held = if accessors + views > 0 {
        opaque_extension(doc).map(|by| Held {
            by,
            accessors,
            views,
        })
    } else {
        None
    };
    if held.is_some() {
        acc_removed.fill(false);
        view_removed.fill(false);
    }
    Ok(Plan {
        accessors: renumber(&acc_removed),
        views: renumber(&view_removed),
        held,
    })
}

/// Rewrite every kept reference to its new index and drop the removed accessors and
/// bufferViews from their arrays. References of replaced samplers are left for the caller
/// to overwrite.
pub(crate) fn apply(doc: &mut Value, replaced: &BTreeSet<SamplerId>, plan: &Plan) -> Result<()> {
    visit_accessor_refs(doc, replaced, &mut |v, place, is_replaced| {
        if !is_replaced {
            let i = index_of(v, place, "accessor", plan.accessors.len())?;
            let new = plan.accessors.get(i).copied().flatten().ok_or_else(|| {
                Error::new(
                    Code::Internal,
                    place,
                    format!("accessor {i} was removed while still in use"),
                )
            })?;
            *v = Value::from(new);
        }
        Ok(())
    })?;
    visit_view_refs(doc, &mut |v, place, owner| {
        let freed = owner.is_some_and(|i| plan.accessors.get(i).copied().flatten().is_none());
        if !freed {
            let i = index_of(v, place, "bufferView", plan.views.len())?;
            let new = plan.views.get(i).copied().flatten().ok_or_else(|| {
                Error::new(
                    Code::Internal,
                    place,
                    format!("bufferView {i} was removed while still in use"),
                )
            })?;
            *v = Value::from(new);
        }
        Ok(())
    })?;
    retain(doc, "accessors", &plan.accessors);
    retain(doc, "bufferViews", &plan.views);
    Ok(())
}

/// Keep the entries of the top-level array `key` that `map` keeps.
fn retain(doc: &mut Value, key: &str, map: &[Option<usize>]) {
    if let Some(arr) = doc.get_mut(key).and_then(Value::as_array_mut) {
        let old = std::mem::take(arr);
        *arr = old
            .into_iter()
            .zip(map)
            .filter_map(|(v, m)| m.map(|_| v))
            .collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn doc() -> Value {
        json!({
            "accessors": [
                {"bufferView": 0, "count": 1},
                {"bufferView": 1, "count": 1},
                {"bufferView": 1, "count": 1, "byteOffset": 4},
                {"bufferView": 2, "count": 1},
                {"count": 1, "sparse": {"count": 1,
                    "indices": {"bufferView": 3}, "values": {"bufferView": 4}}},
                {"bufferView": 5, "count": 1}
            ],
            "bufferViews": [{}, {}, {}, {}, {}, {}, {}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
            "animations": [{"samplers": [
                {"input": 1, "output": 2},
                {"input": 1, "output": 3},
                {"input": 3, "output": 4}
            ]}],
            "images": [{"bufferView": 6}]
        })
    }

    #[test]
    fn frees_only_what_replaced_samplers_alone_used() {
        let mut d = doc();
        // Replace sampler 0 and 2; sampler 1 keeps accessors 1 and 3 alive.
        let replaced: BTreeSet<SamplerId> = [(0, 0), (0, 2)].into();
        let p = plan(&mut d, &replaced).expect("plan");
        assert_eq!(
            p.accessors,
            vec![Some(0), Some(1), None, Some(2), None, Some(3)]
        );
        // View 1 is still used by accessor 1; views 3 and 4 were accessor 4's sparse data.
        assert_eq!(
            p.views,
            vec![Some(0), Some(1), Some(2), None, None, Some(3), Some(4)]
        );
        apply(&mut d, &replaced, &p).expect("apply");
        assert_eq!(d["accessors"].as_array().map(Vec::len), Some(4));
        assert_eq!(d["bufferViews"].as_array().map(Vec::len), Some(5));
        assert_eq!(
            d["animations"][0]["samplers"][1],
            json!({"input": 1, "output": 2})
        );
        assert_eq!(d["accessors"][3]["bufferView"], json!(3));
        assert_eq!(d["images"][0]["bufferView"], json!(4));
    }

    #[test]
    fn out_of_range_references_are_placed_errors() {
        let mut d = json!({
            "accessors": [{"count": 1}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}, {"attributes": {}, "indices": 99}]}]
        });
        let e = plan(&mut d, &BTreeSet::new()).expect_err("99 is out of range");
        assert_eq!(e.place, "meshes[0].primitives[1].indices");
        assert_eq!(e.message, "accessor 99 does not exist");

        let mut d = json!({"accessors": [{"bufferView": -1}]});
        let e = plan(&mut d, &BTreeSet::new()).expect_err("negative");
        assert_eq!(e.place, "accessors[0].bufferView");
    }

    #[test]
    fn every_reference_kind_is_renumbered() {
        // Accessor 0 and view 0 belong to the replaced sampler only; everything shifts by one.
        let mut d = json!({
            "accessors": [
                {"bufferView": 0}, {"bufferView": 1}, {"bufferView": 2}, {"bufferView": 3},
                {"bufferView": 4}, {"bufferView": 5}, {"bufferView": 6}
            ],
            "bufferViews": [{}, {}, {}, {}, {}, {}, {}, {}, {}],
            "meshes": [{"primitives": [{
                "attributes": {"POSITION": 1},
                "indices": 2,
                "targets": [{"POSITION": 3}],
                "extensions": {"KHR_draco_mesh_compression": {
                    "bufferView": 7, "attributes": {"POSITION": 0}}}
            }]}],
            "skins": [{"joints": [0], "inverseBindMatrices": 4}],
            "nodes": [{"extensions": {"EXT_mesh_gpu_instancing": {
                "attributes": {"TRANSLATION": 5}}}}],
            "images": [{"bufferView": 8}],
            "animations": [{"samplers": [{"input": 0, "output": 6}, {"input": 6, "output": 6}]}],
            "extensions": {"EXT_structural_metadata": {"propertyTables": [{"count": 1,
                "properties": {"name": {"values": 8, "stringOffsets": 7}}}]}}
        });
        let replaced: BTreeSet<SamplerId> = [(0, 0)].into();
        let p = plan(&mut d, &replaced).expect("plan");
        apply(&mut d, &replaced, &p).expect("apply");
        let prim = &d["meshes"][0]["primitives"][0];
        assert_eq!(prim["attributes"]["POSITION"], json!(0));
        assert_eq!(prim["indices"], json!(1));
        assert_eq!(prim["targets"][0]["POSITION"], json!(2));
        let draco = &prim["extensions"]["KHR_draco_mesh_compression"];
        // Draco's attribute ids are not accessor indices: untouched.
        assert_eq!(
            draco,
            &json!({"bufferView": 6, "attributes": {"POSITION": 0}})
        );
        assert_eq!(d["skins"][0]["inverseBindMatrices"], json!(3));
        assert_eq!(
            d["nodes"][0]["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]["TRANSLATION"],
            json!(4)
        );
        assert_eq!(d["images"][0]["bufferView"], json!(7));
        let prop = &d["extensions"]["EXT_structural_metadata"]["propertyTables"][0]["properties"];
        assert_eq!(prop["name"], json!({"values": 7, "stringOffsets": 6}));
        assert_eq!(
            d["animations"][0]["samplers"][1],
            json!({"input": 5, "output": 5})
        );
        let views: Vec<Value> = (0..6)
            .map(|i| d["accessors"][i]["bufferView"].clone())
            .collect();
        assert_eq!(views, (0..6).map(|i| json!(i)).collect::<Vec<_>>());
    }

    #[test]
    fn opaque_extensions_are_unknown_ones_holding_integers() {
        let place = |d: Value| opaque_extension(&d).map(|o| (o.name, o.place));
        // Known, followed, integer-free, or in extras: not opaque.
        let d = json!({
            "materials": [{"extensions": {"KHR_materials_clearcoat": {"clearcoatTexture": {"index": 0,
                "extensions": {"KHR_texture_transform": {"texCoord": 1}}}}}}],
            "meshes": [{"primitives": [{"extensions": {"KHR_draco_mesh_compression": {"bufferView": 0}}}]}],
            "bufferViews": [{"extensions": {"EXT_meshopt_compression": {"buffer": 1, "byteLength": 8}}}],
            "nodes": [{"extensions": {"VENDOR_tag": {"label": "x", "w": 1.5, "on": true},
                                      "MSFT_lod": {"ids": [1, 2]}},
                       "extras": {"extensions": {"VENDOR_hidden": {"i": 3}}}}]
        });
        assert_eq!(place(d), None);
        // An unknown extension with an integer anywhere, also nested in a known one.
        let d = json!({
            "nodes": [{}, {"extensions": {"VENDOR_tag": {"label": "x"}, "VENDOR_lod": {"ids": [{"a": 7}]}}}],
            "extensions": {"VENDOR_root": {"n": 1}}
        });
        assert_eq!(
            place(d),
            Some(("VENDOR_lod".into(), "nodes[1].extensions.VENDOR_lod".into()))
        );
        let d = json!({"materials": [{"extensions": {"KHR_materials_sheen": {"sheenColorTexture":
            {"index": 0, "extensions": {"VENDOR_tex": {"image": 2}}}}}}]});
        assert_eq!(
            place(d).map(|p| p.1),
            Some("materials[0].extensions.KHR_materials_sheen.sheenColorTexture.extensions.VENDOR_tex".into())
        );
        // Negative numbers and floats are not indices.
        assert_eq!(
            place(json!({"extensions": {"VENDOR_x": {"a": -1, "b": 2.0}}})),
            None
        );
    }

    #[test]
    fn an_opaque_extension_holds_compaction_back() {
        let mut d = doc();
        d["nodes"] = json!([{"extensions": {"VENDOR_outline": {"indices": 2}}}]);
        let replaced: BTreeSet<SamplerId> = [(0, 0), (0, 2)].into();
        let before = d.clone();
        let p = plan(&mut d, &replaced).expect("plan");
        assert_eq!(p.accessors, (0..6).map(Some).collect::<Vec<_>>());
        assert_eq!(p.views, (0..7).map(Some).collect::<Vec<_>>());
        let held = p.held.clone().expect("held");
        assert_eq!(held.by.place, "nodes[0].extensions.VENDOR_outline");
        // What the plan above (without the extension) removes: accessors 2 and 4, views 3, 4.
        assert_eq!((held.accessors, held.views), (2, 2));
        apply(&mut d, &replaced, &p).expect("apply");
        assert_eq!(d, before);
        // With nothing to free there is nothing to hold, and no warning.
        let p = plan(&mut d, &BTreeSet::new()).expect("plan");
        assert_eq!(p.held, None);
    }

    #[test]
    fn nothing_replaced_changes_nothing() {
        let mut d = doc();
        let before = d.clone();
        let p = plan(&mut d, &BTreeSet::new()).expect("plan");
        apply(&mut d, &BTreeSet::new(), &p).expect("apply");
        assert_eq!(d, before);
    }
}
