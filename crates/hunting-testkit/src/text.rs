//! Text inputs: arbitrary text, and token- and line-level mutations of seed files.

use std::borrow::Cow;
use std::sync::Arc;

use proptest::prelude::*;

/// Replacements every format is tried with: numbers a parser must refuse or survive
/// (non-finite, overflowing, subnormal, negative, integer limits), malformed numbers and
/// separators, comment and structure characters, and odd Unicode.
const SPECIAL: &[&str] = &[
    "NaN",
    "nan",
    "inf",
    "-inf",
    "Infinity",
    "1e308",
    "1.7976931348623157e308",
    "1e309",
    "-1e400",
    "1e-320",
    "4.9e-324",
    "-1e-300",
    "0",
    "-0",
    "0.0",
    "-1",
    "1",
    "2",
    "3",
    "7",
    "1e20",
    "18446744073709551616",
    "-9223372036854775809",
    "9007199254740993",
    "",
    "x",
    "1.2.3",
    "--1",
    "+1",
    "0x10",
    "1_000",
    "1,5",
    "\u{661}",
    "\"",
    "\\",
    "{",
    "}",
    "[",
    "]",
    ",",
    ":",
    ";",
    "=",
    "#",
    "!",
    "%",
    " ",
    "\t",
    "\n",
    "\r\n",
    "\r",
    "\u{0}",
    "\u{feff}",
    "é",
    "\u{202e}",
    "null",
    "true",
];

/// A token of a seed: a run of word characters (numbers, keywords), a run of blanks, a
/// newline, or one other character. `number` marks tokens that read as `f64`.
#[derive(Debug, Clone)]
struct Token<'a> {
    text: Cow<'a, str>,
    number: bool,
}

fn is_word(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '_' | '.' | '+' | '-')
}

/// A token of a seed as its byte range, and whether it is a number.
type TokenSpan = (std::ops::Range<usize>, bool);

/// Byte ranges of the tokens of `text` and whether each is a number.
fn tokenize(text: &str) -> Vec<TokenSpan> {
    let mut tokens = Vec::new();
    let mut chars = text.char_indices().peekable();
    while let Some((start, c)) = chars.next() {
        let mut end = start + c.len_utf8();
        let same = |d: char| {
            if is_word(c) {
                is_word(d)
            } else if c == ' ' || c == '\t' {
                d == ' ' || d == '\t'
            } else {
                false
            }
        };
        while let Some(&(i, d)) = chars.peek() {
            if !same(d) {
                break;
            }
            end = i + d.len_utf8();
            chars.next();
        }
        let number = text[start..end].parse::<f64>().is_ok();
        tokens.push((start..end, number));
    }
    tokens
}

/// A position in a sequence whose length is known only when the edit is applied: the
/// fraction `0 / 2^64` of the length (as proptest's `sample::Index`, which cannot be built
/// in a unit test). It shrinks toward the first element.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pick(pub(crate) u64);

impl Pick {
    /// The position in a sequence of `len` > 0 elements.
    pub(crate) fn of(self, len: usize) -> usize {
        ((len as u128 * u128::from(self.0)) >> 64) as usize
    }

    /// The pick of element `k` of `len` (for unit tests of the edits).
    #[cfg(test)]
    pub(crate) fn nth(k: usize, len: usize) -> Pick {
        Pick(((k as u128) << 64).div_ceil(len as u128) as u64)
    }
}

/// Any position.
pub(crate) fn pick() -> impl Strategy<Value = Pick> + Clone {
    any::<u64>().prop_map(Pick)
}

/// What replaces a number token.
#[derive(Debug, Clone)]
pub(crate) enum NumberEdit {
    /// One of [`SPECIAL`] or the caller's dictionary.
    Word(Cow<'static, str>),
    /// Any `f64` bit pattern (finite or not), written as Rust prints it.
    Value(f64),
    /// The number negated.
    Negate,
    /// The number times 10^k.
    Scale(i16),
    /// The number plus one unit in the last place (a near-duplicate).
    NextUp,
}

/// One edit of a token sequence; indices are resolved against the current length.
#[derive(Debug, Clone)]
pub(crate) enum TextEdit {
    Delete(Pick),
    Duplicate(Pick),
    Swap(Pick, Pick),
    Replace(Pick, Cow<'static, str>),
    Number(Pick, NumberEdit),
    DeleteLine(Pick),
    DuplicateLine(Pick),
    SwapLines(Pick, Pick),
    Insert(Pick, String),
    /// Cut the text at this fraction of its bytes (on a character boundary).
    Truncate(Pick),
}

fn word(dictionary: &'static [&'static str]) -> BoxedStrategy<Cow<'static, str>> {
    let special = proptest::sample::select(SPECIAL).prop_map(Cow::Borrowed);
    if dictionary.is_empty() {
        special.boxed()
    } else {
        prop_oneof![
            special,
            proptest::sample::select(dictionary).prop_map(Cow::Borrowed),
        ]
        .boxed()
    }
}

fn number_edit(dictionary: &'static [&'static str]) -> impl Strategy<Value = NumberEdit> {
    prop_oneof![
        3 => word(dictionary).prop_map(NumberEdit::Word),
        2 => any::<u64>().prop_map(|bits| NumberEdit::Value(f64::from_bits(bits))),
        1 => any::<f64>().prop_map(NumberEdit::Value),
        1 => Just(NumberEdit::Negate),
        1 => (-330i16..330).prop_map(NumberEdit::Scale),
        1 => Just(NumberEdit::NextUp),
    ]
}

/// One text edit; `mutated_json` adds a few to some of its documents.
pub(crate) fn mutated_text_edits(
    dictionary: &'static [&'static str],
) -> impl Strategy<Value = TextEdit> {
    prop_oneof![
        2 => pick().prop_map(TextEdit::Delete),
        1 => pick().prop_map(TextEdit::Duplicate),
        1 => (pick(), pick()).prop_map(|(a, b)| TextEdit::Swap(a, b)),
        2 => (pick(), word(dictionary)).prop_map(|(i, w)| TextEdit::Replace(i, w)),
        6 => (pick(), number_edit(dictionary)).prop_map(|(i, e)| TextEdit::Number(i, e)),
        2 => pick().prop_map(TextEdit::DeleteLine),
        1 => pick().prop_map(TextEdit::DuplicateLine),
        1 => (pick(), pick()).prop_map(|(a, b)| TextEdit::SwapLines(a, b)),
        1 => (pick(), ".{0,8}").prop_map(|(i, s)| TextEdit::Insert(i, s)),
        1 => pick().prop_map(TextEdit::Truncate),
    ]
}

fn format_number(x: f64) -> String {
    // Both notations occur in real files; `{:e}` of a whole number has no '.', `{}` may.
    if x.abs() >= 1e6 || (x != 0.0 && x.abs() < 1e-4) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        x
    } else if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

/// Token ranges of the lines (each line's tokens including its newline).
fn lines(tokens: &[Token<'_>]) -> Vec<std::ops::Range<usize>> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, t) in tokens.iter().enumerate() {
        if t.text == "\n" {
            out.push(start..i + 1);
            start = i + 1;
        }
    }
    if start < tokens.len() {
        out.push(start..tokens.len());
    }
    out
}

/// `text` with the `edits` applied (tokenized here; seeds are tokenized once instead).
pub(crate) fn apply_edits(text: &str, edits: &[TextEdit]) -> String {
    if edits.is_empty() {
        return text.to_string();
    }
    apply(text, &tokenize(text), edits)
}

fn apply(seed: &str, ranges: &[TokenSpan], edits: &[TextEdit]) -> String {
    let mut tokens: Vec<Token<'_>> = ranges
        .iter()
        .map(|(r, number)| Token {
            text: Cow::Borrowed(&seed[r.clone()]),
            number: *number,
        })
        .collect();
    let mut truncate = None;
    for edit in edits {
        apply_one(&mut tokens, edit, &mut truncate);
    }
    let mut text: String = tokens.iter().map(|t| t.text.as_ref()).collect();
    if let Some(at) = truncate {
        let mut at: usize = at.of(text.len() + 1);
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        text.truncate(at);
    }
    text
}

fn apply_one<'a>(tokens: &mut Vec<Token<'a>>, edit: &TextEdit, truncate: &mut Option<Pick>) {
    let n = tokens.len();
    match edit {
        TextEdit::Truncate(at) => *truncate = Some(*at),
        TextEdit::Insert(i, s) => {
            let at = i.of(n + 1);
            tokens.insert(
                at,
                Token {
                    text: Cow::Owned(s.clone()),
                    number: false,
                },
            );
        }
        _ if n == 0 => {}
        TextEdit::Delete(i) => {
            tokens.remove(i.of(n));
        }
        TextEdit::Duplicate(i) => {
            let t = tokens[i.of(n)].clone();
            tokens.insert(i.of(n), t);
        }
        TextEdit::Swap(a, b) => tokens.swap(a.of(n), b.of(n)),
        TextEdit::Replace(i, w) => {
            tokens[i.of(n)] = Token {
                number: w.parse::<f64>().is_ok(),
                text: Cow::Owned(w.to_string()),
            };
        }
        TextEdit::Number(i, e) => {
            let numbers: Vec<usize> = (0..n).filter(|&k| tokens[k].number).collect();
            if numbers.is_empty() {
                return;
            }
            let k = numbers[i.of(numbers.len())];
            let old: f64 = tokens[k].text.parse().unwrap_or(0.0);
            let new = match e {
                NumberEdit::Word(w) => w.to_string(),
                NumberEdit::Value(x) => format_number(*x),
                NumberEdit::Negate => format_number(-old),
                NumberEdit::Scale(p) => format_number(old * 10f64.powi(i32::from(*p))),
                NumberEdit::NextUp => format!("{:e}", next_up(old)),
            };
            tokens[k] = Token {
                number: new.parse::<f64>().is_ok(),
                text: Cow::Owned(new),
            };
        }
        TextEdit::DeleteLine(i) | TextEdit::DuplicateLine(i) => {
            let lines = lines(tokens);
            let line = lines[i.of(lines.len())].clone();
            if matches!(edit, TextEdit::DeleteLine(_)) {
                tokens.drain(line);
            } else {
                let copy: Vec<Token<'a>> = tokens[line.clone()].to_vec();
                let at = line.end;
                tokens.splice(at..at, copy);
            }
        }
        TextEdit::SwapLines(a, b) => {
            let lines = lines(tokens);
            let (a, b) = (
                lines[a.of(lines.len())].clone(),
                lines[b.of(lines.len())].clone(),
            );
            let (first, second) = if a.start <= b.start { (a, b) } else { (b, a) };
            if first.start == second.start {
                return;
            }
            let mut out: Vec<Token<'a>> = Vec::with_capacity(n);
            out.extend_from_slice(&tokens[..first.start]);
            out.extend_from_slice(&tokens[second.clone()]);
            out.extend_from_slice(&tokens[first.end..second.start]);
            out.extend_from_slice(&tokens[first.clone()]);
            out.extend_from_slice(&tokens[second.end..]);
            *tokens = out;
        }
    }
}

/// Mutations of the `seeds` (valid files of the format): one to eight token edits (delete,
/// duplicate, swap, replace by a special word or one of the format's `dictionary`; a
/// number replaced by a non-finite, overflowing, subnormal, negated, scaled or
/// nearly-equal value), line edits (delete, duplicate, swap) and truncation. Most edits
/// touch numbers, so most inputs stay well-formed and reach the value checks.
pub fn mutated_text(
    seeds: Vec<String>,
    dictionary: &'static [&'static str],
) -> impl Strategy<Value = String> {
    assert!(!seeds.is_empty(), "mutated_text needs a seed");
    let tokenized: Arc<Vec<(String, Vec<TokenSpan>)>> = Arc::new(
        seeds
            .into_iter()
            .map(|s| {
                let t = tokenize(&s);
                (s, t)
            })
            .collect(),
    );
    (
        pick(),
        proptest::collection::vec(mutated_text_edits(dictionary), 1..8),
    )
        .prop_map(move |(seed, edits)| {
            let (text, ranges) = &tokenized[seed.of(tokenized.len())];
            apply(text, ranges, &edits)
        })
}

/// Arbitrary text: random bytes read as UTF-8 (lossily, as every parser reads `&str`),
/// random Unicode, and a soup of the format's words, [`SPECIAL`] words, numbers and line
/// breaks, which gets further into a parser than noise does.
pub fn arbitrary_text(dictionary: &'static [&'static str]) -> impl Strategy<Value = String> {
    let soup_token = prop_oneof![
        4 => word(dictionary).prop_map(|w| w.into_owned()),
        2 => any::<f64>().prop_map(format_number),
        1 => (-100i32..100).prop_map(|i| i.to_string()),
        2 => Just(" ".to_string()),
        2 => Just("\n".to_string()),
    ];
    prop_oneof![
        proptest::collection::vec(any::<u8>(), 0..512)
            .prop_map(|b| String::from_utf8_lossy(&b).into_owned()),
        any::<String>(),
        proptest::collection::vec(soup_token, 0..200).prop_map(|t| t.concat()),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_cover_the_text_and_find_the_numbers() {
        let text = "a = 1.5e3 ! x\n  -2,3\n";
        let t = tokenize(text);
        let joined: String = t.iter().map(|(r, _)| &text[r.clone()]).collect();
        assert_eq!(joined, text);
        let numbers: Vec<&str> = t
            .iter()
            .filter(|(_, n)| *n)
            .map(|(r, _)| &text[r.clone()])
            .collect();
        assert_eq!(numbers, ["1.5e3", "-2", "3"]);
    }

    #[test]
    fn edits_do_what_they_say() {
        let seed = "1 2\n3 4\n";
        let ranges = tokenize(seed);
        let first = Pick(0);
        let last = Pick(u64::MAX);
        assert_eq!(
            apply(seed, &ranges, &[TextEdit::DeleteLine(first)]),
            "3 4\n"
        );
        assert_eq!(
            apply(seed, &ranges, &[TextEdit::SwapLines(first, last)]),
            "3 4\n1 2\n"
        );
        assert_eq!(
            apply(seed, &ranges, &[TextEdit::Number(last, NumberEdit::Negate)]),
            "1 2\n3 -4\n"
        );
        assert_eq!(apply(seed, &ranges, &[TextEdit::Truncate(first)]), "");
    }
}
