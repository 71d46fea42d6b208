//! Small, placed readers for `serde_json::Value` documents: every wrong type, negative or
//! missing index becomes an input error (`WRONG_TYPE`, `REQUIRED_MISSING`, `INDEX_OUT_OF_RANGE`)
//! at the property's place instead of a panic.
//!
//! The loader decodes the document itself (the `gltf` crate panics on some malformed input and
//! does not know `KHR_animation_pointer`); these helpers keep that decoding short.

use serde_json::Value;

use crate::error::{Code, Error, Result};

/// `parent.key` as a place string (`parent` may be empty).
pub fn join(parent: &str, key: &str) -> String {
    if parent.is_empty() {
        key.to_string()
    } else {
        format!("{parent}.{key}")
    }
}

/// The JSON type name of `v`, for messages.
pub fn type_name(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// `obj[key]` as a non-negative integer, if present. `place` is the object's place.
pub fn opt_usize(obj: &Value, key: &str, place: &str) -> Result<Option<usize>> {
    match obj.get(key) {
        None => Ok(None),
        Some(v) => match v.as_u64().and_then(|n| usize::try_from(n).ok()) {
            Some(n) => Ok(Some(n)),
            None => Err(Error::new(
                Code::WrongType,
                join(place, key),
                format!("must be a non-negative integer, found {v}"),
            )),
        },
    }
}

/// `obj[key]` as a non-negative integer; missing is an error.
pub fn req_usize(obj: &Value, key: &str, place: &str) -> Result<usize> {
    opt_usize(obj, key, place)?.ok_or_else(|| {
        Error::new(
            Code::RequiredMissing,
            join(place, key),
            "is required but missing",
        )
    })
}

/// `obj[key]` as a non-negative integer that fits in `u64`, if present.
pub fn opt_u64(obj: &Value, key: &str, place: &str) -> Result<Option<u64>> {
    match obj.get(key) {
        None => Ok(None),
        Some(v) => match v.as_u64() {
            Some(n) => Ok(Some(n)),
            None => Err(Error::new(
                Code::WrongType,
                join(place, key),
                format!("must be a non-negative integer, found {v}"),
            )),
        },
    }
}

/// `obj[key]` as a string, if present.
pub fn opt_str<'a>(obj: &'a Value, key: &str, place: &str) -> Result<Option<&'a str>> {
    match obj.get(key) {
        None => Ok(None),
        Some(Value::String(s)) => Ok(Some(s)),
        Some(v) => Err(Error::new(
            Code::WrongType,
            join(place, key),
            format!("must be a string, found {}", type_name(v)),
        )),
    }
}

/// `obj[key]` as a boolean, `false` when absent.
pub fn opt_bool(obj: &Value, key: &str, place: &str) -> Result<bool> {
    match obj.get(key) {
        None => Ok(false),
        Some(Value::Bool(b)) => Ok(*b),
        Some(v) => Err(Error::new(
            Code::WrongType,
            join(place, key),
            format!("must be a boolean, found {}", type_name(v)),
        )),
    }
}

/// `obj[key]` as an array; absent is an empty array.
pub fn opt_array<'a>(obj: &'a Value, key: &str, place: &str) -> Result<&'a [Value]> {
    match obj.get(key) {
        None => Ok(&[]),
        Some(Value::Array(a)) => Ok(a),
        Some(v) => Err(Error::new(
            Code::WrongType,
            join(place, key),
            format!("must be an array, found {}", type_name(v)),
        )),
    }
}

/// `v` itself, checked to be an object (`place` names it).
pub fn object<'a>(v: &'a Value, place: &str) -> Result<&'a Value> {
    if v.is_object() {
        Ok(v)
    } else {
        Err(Error::new(
            Code::WrongType,
            place,
            format!("must be an object, found {}", type_name(v)),
        ))
    }
}

/// The top-level array `key` of the document, item `index`, checked to be an object.
/// `user` is the place of the property holding the index (for a missing item's message).
pub fn item<'a>(doc: &'a Value, key: &str, index: usize, user: &str) -> Result<&'a Value> {
    let items = opt_array(doc, key, "")?;
    match items.get(index) {
        Some(v) => object(v, &format!("{key}[{index}]")),
        None => Err(Error::new(
            Code::IndexOutOfRange,
            user,
            format!(
                "refers to {key}[{index}], but the document has {} {key}",
                items.len()
            ),
        )),
    }
}

/// Read `v` as an index into an array of `len` objects of kind `what`.
pub fn index_of(v: &Value, place: &str, what: &str, len: usize) -> Result<usize> {
    let i = v
        .as_u64()
        .and_then(|i| usize::try_from(i).ok())
        .ok_or_else(|| Error::new(Code::WrongType, place, format!("not a {what} index: {v}")))?;
    if i >= len {
        return Err(Error::new(
            Code::IndexOutOfRange,
            place,
            format!("{what} {i} does not exist"),
        ));
    }
    Ok(i)
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn wrong_types_are_placed() {
        let v = json!({"a": -1, "b": "x", "c": 3, "d": {}});
        let e = req_usize(&v, "a", "accessors[2]").unwrap_err();
        assert_eq!(e.place, "accessors[2].a");
        assert!(e.message.contains("non-negative integer"), "{e}");
        assert_eq!(req_usize(&v, "z", "p").unwrap_err().place, "p.z");
        assert_eq!(opt_str(&v, "c", "p").unwrap_err().place, "p.c");
        assert_eq!(opt_array(&v, "d", "").unwrap_err().place, "d");
        assert_eq!(req_usize(&v, "c", "").unwrap(), 3);
    }

    #[test]
    fn missing_item_names_the_user() {
        let doc = json!({"accessors": [{}]});
        let e = item(&doc, "accessors", 4, "animations[0].samplers[1].input").unwrap_err();
        assert_eq!(e.place, "animations[0].samplers[1].input");
        assert!(e.message.contains("accessors[4]"), "{e}");
        assert!(item(&doc, "accessors", 0, "x").is_ok());
    }
}
