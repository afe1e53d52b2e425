//! Small helpers shared by the readers and writers: typed access to `serde_json::Value` with
//! precise messages, and number/string formatting for the hand-laid-out output.
//!
//! Readers return `Result<_, String>` messages without location; callers prefix the object and
//! wrap them in an [`IoError`](crate::IoError).

use serde_json::{Map, Value};

use crate::IoError;

/// Parses text into a `Value`; malformed JSON keeps line and column. serde_json's recursion
/// limit (128 levels) is kept, so deeply nested input is an error, not a stack overflow.
///
/// Stricter than `serde_json::from_str` in one way and laxer in another: a key repeated in one
/// object is an error naming the key (serde_json would keep the last one silently, so
/// `"radius": 5, "radius": -5` would be read as -5), and a leading UTF-8 byte order mark,
/// which some editors write, is skipped.
pub(crate) fn parse(text: &str) -> Result<Value, IoError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut de = serde_json::Deserializer::from_str(text);
    let v = serde::de::DeserializeSeed::deserialize(Strict, &mut de).map_err(IoError::from)?;
    de.end().map_err(IoError::from)?;
    Ok(v)
}

/// Deserialises a `Value` like `Value`'s own impl, refusing repeated keys.
#[derive(Clone, Copy)]
struct Strict;

impl<'de> serde::de::DeserializeSeed<'de> for Strict {
    type Value = Value;

    fn deserialize<D: serde::Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> serde::de::Visitor<'de> for Strict {
    type Value = Value;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_bool<E>(self, b: bool) -> Result<Value, E> {
        Ok(Value::Bool(b))
    }

    fn visit_i64<E>(self, x: i64) -> Result<Value, E> {
        Ok(Value::from(x))
    }

    fn visit_u64<E>(self, x: u64) -> Result<Value, E> {
        Ok(Value::from(x))
    }

    fn visit_f64<E>(self, x: f64) -> Result<Value, E> {
        // serde_json only produces finite numbers; `from_f64` would map others to null.
        Ok(serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number))
    }

    fn visit_str<E>(self, s: &str) -> Result<Value, E> {
        Ok(Value::String(s.to_string()))
    }

    fn visit_string<E>(self, s: String) -> Result<Value, E> {
        Ok(Value::String(s))
    }

    fn visit_unit<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_none<E>(self) -> Result<Value, E> {
        Ok(Value::Null)
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        let mut out = Vec::new();
        while let Some(v) = seq.next_element_seed(Strict)? {
            out.push(v);
        }
        Ok(Value::Array(out))
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        let mut out = Map::new();
        while let Some(key) = map.next_key::<String>()? {
            if out.contains_key(&key) {
                return Err(serde::de::Error::custom(format!(
                    "key {} appears twice in one object",
                    string(&key)
                )));
            }
            let v = map.next_value_seed(Strict)?;
            out.insert(key, v);
        }
        Ok(Value::Object(out))
    }
}

/// A short description of a value's type for messages, e.g. `a string "NaN"`.
pub(crate) fn describe(v: &Value) -> String {
    match v {
        Value::Null => "null".to_string(),
        Value::Bool(b) => format!("the boolean {b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => {
            let short: String = s.chars().take(40).collect();
            let more = if short.len() < s.len() { "..." } else { "" };
            format!("the string {:?}{more}", short)
        }
        Value::Array(a) => format!("an array of {} element(s)", a.len()),
        Value::Object(_) => "an object".to_string(),
    }
}

/// The value as a JSON object.
pub(crate) fn as_object<'a>(v: &'a Value, what: &str) -> Result<&'a Map<String, Value>, String> {
    v.as_object()
        .ok_or_else(|| format!("{what} must be a JSON object, got {}", describe(v)))
}

/// A required field of an object.
pub(crate) fn field<'a>(obj: &'a Map<String, Value>, key: &str) -> Result<&'a Value, String> {
    obj.get(key).ok_or_else(|| format!("missing field \"{key}\""))
}

/// A number (JSON numbers parsed by serde_json are always finite).
pub(crate) fn number(v: &Value, what: &str) -> Result<f64, String> {
    match v.as_f64() {
        Some(x) if x.is_finite() => Ok(x),
        _ => Err(format!("\"{what}\" must be a number, got {}", describe(v))),
    }
}

/// A required number field.
pub(crate) fn number_field(obj: &Map<String, Value>, key: &str) -> Result<f64, String> {
    number(field(obj, key)?, key)
}

/// A required string field.
pub(crate) fn string_field<'a>(obj: &'a Map<String, Value>, key: &str) -> Result<&'a str, String> {
    let v = field(obj, key)?;
    v.as_str()
        .ok_or_else(|| format!("\"{key}\" must be a string, got {}", describe(v)))
}

/// A non-negative integer (ids, counts): `3` is one, `3.0`, `-1` and `"3"` are not.
pub(crate) fn uint(v: &Value, what: &str) -> Result<u64, String> {
    v.as_u64()
        .ok_or_else(|| format!("\"{what}\" must be a non-negative integer, got {}", describe(v)))
}

/// An array of numbers with a length in `lens`, e.g. a pose `[x, y, theta]`.
pub(crate) fn numbers(v: &Value, what: &str, lens: &[usize], shape: &str) -> Result<Vec<f64>, String> {
    let arr = v
        .as_array()
        .ok_or_else(|| format!("\"{what}\" must be {shape}, got {}", describe(v)))?;
    if !lens.contains(&arr.len()) {
        return Err(format!(
            "\"{what}\" must be {shape}, got an array of {} element(s)",
            arr.len()
        ));
    }
    arr.iter()
        .enumerate()
        .map(|(i, x)| number(x, &format!("{what}[{i}]")))
        .collect()
}

/// Shortest representation that reads back as the same f64 (`1000.0`, `0.1`, `1e300`).
/// Non-finite numbers, which JSON cannot hold, are written as `null`.
pub(crate) fn num(x: f64) -> String {
    if x.is_finite() {
        serde_json::to_string(&x).expect("finite f64 serializes")
    } else {
        "null".to_string()
    }
}

/// A JSON string literal.
pub(crate) fn string(s: &str) -> String {
    serde_json::to_string(s).expect("str serializes")
}

/// `[a, b, c]` of numbers.
pub(crate) fn num_array(xs: &[f64]) -> String {
    let parts: Vec<String> = xs.iter().map(|&x| num(x)).collect();
    format!("[{}]", parts.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_shortest() {
        for x in [0.0, -0.0, 1000.0, 0.1, 1e300, 5e-324, 126.2, -3.25, 1.0 / 3.0] {
            let s = num(x);
            let back: f64 = serde_json::from_str(&s).unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{x} -> {s}");
        }
        // Needs serde_json's float_roundtrip: the default parser misreads some of these by an ulp.
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..20_000 {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let x = (state >> 11) as f64 / (1u64 << 53) as f64 * 2000.0 - 500.0;
            let back: f64 = serde_json::from_str(&num(x)).unwrap();
            assert_eq!(back.to_bits(), x.to_bits(), "{x}");
        }
        let x = 92.000_007_629_394_53_f64;
        assert_eq!(parse(&num(x)).unwrap().as_f64().unwrap().to_bits(), x.to_bits());
        assert_eq!(num(1000.0), "1000.0");
        assert_eq!(num(f64::NAN), "null");
    }

    #[test]
    fn repeated_keys_are_refused_and_a_bom_is_skipped() {
        let e = parse(r#"{"a": {"radius": 5, "radius": -5}}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("key \"radius\" appears twice in one object"), "{e}");
        assert!(e.starts_with("malformed JSON at line 1, column "), "{e}");
        let v = parse("\u{feff}{\"a\": [1, -2, 0.5, null, true, \"x\"]}").unwrap();
        assert_eq!(v, serde_json::json!({"a": [1, -2, 0.5, null, true, "x"]}));
        assert!(parse("[1] 2").is_err(), "trailing characters");
        assert!(parse("\u{feff}\u{feff}{}").is_err(), "only one mark is skipped");
    }

    #[test]
    fn messages_name_the_type() {
        let v: Value = serde_json::from_str(r#"["NaN", null, 3]"#).unwrap();
        let e = numbers(&v, "start", &[3], "[x, y, theta]").unwrap_err();
        assert!(
            e.contains("\"start[0]\" must be a number, got the string \"NaN\""),
            "{e}"
        );
        let v: Value = serde_json::from_str("-1").unwrap();
        assert!(
            uint(&v, "id")
                .unwrap_err()
                .contains("non-negative integer, got the number -1")
        );
        let v: Value = serde_json::from_str("3.0").unwrap();
        assert!(uint(&v, "id").is_err());
    }
}
