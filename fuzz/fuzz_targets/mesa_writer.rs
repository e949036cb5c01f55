//! The MESA-format and CSV writers (`kelvin::io::Table::to_mesa_string`, `to_csv_string`),
//! as a round trip.
//!
//! Input: structured bytes that build an arbitrary table (header entries, column names, rows
//! of floats, integers and strings; sometimes a ragged row). The table is written in both
//! formats and read back by the small independent readers below (the MESA layout of
//! `star/private/history.f90` as `mesa_reader` reads it: whitespace-separated tokens, strings
//! quoted; CSV as RFC 4180). Checks: a ragged table is refused with a typed error; otherwise
//! every cell reads back equal — floats bit for bit, non-finite floats as MESA's `-1d99`
//! sentinel (and counted) or as `NaN` in CSV, strings with their blanks written as `_` in
//! MESA files.
#![no_main]

use kelvin::io::{Cell, Table};
use kelvin_fuzz::same_bits;
use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

/// What the generated tables may contain.
struct Limits {
    /// Longest name (header entry or column).
    name_max: usize,
    /// Longest string cell.
    str_max: usize,
    /// Whether string cells may contain line breaks.
    line_breaks: bool,
}

/// The writer pads each token to 40 characters and relies on the padding to separate tokens
/// (a 40-character name or a 38-character string runs into its neighbour), and it does not
/// quote CSV strings holding line breaks (fuzz/README.md, findings). By default the tables stay
/// inside those limits; `KELVIN_FUZZ_MESA_FULL=1` lifts them, to check a fixed writer.
fn limits() -> &'static Limits {
    static L: OnceLock<Limits> = OnceLock::new();
    L.get_or_init(|| {
        if std::env::var_os("KELVIN_FUZZ_MESA_FULL").is_some_and(|v| v == "1") {
            Limits {
                name_max: 64,
                str_max: 64,
                line_breaks: true,
            }
        } else {
            Limits {
                name_max: 39,
                str_max: 37,
                line_breaks: false,
            }
        }
    })
}

const NAME_CHARS: &[u8] = b"abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_";

fn name(u: &mut Unstructured) -> Result<String> {
    let n = u.int_in_range(1..=limits().name_max)?;
    (0..n)
        .map(|_| Ok(char::from(*u.choose(NAME_CHARS)?)))
        .collect()
}

fn string(u: &mut Unstructured) -> Result<String> {
    let n = u.int_in_range(0..=limits().str_max)?;
    let mut s = String::new();
    for _ in 0..n {
        let c = match u.int_in_range(0..=15)? {
            0 => ' ',
            1 => ',',
            2 => '"',
            3 => '\t',
            4 if limits().line_breaks => '\n',
            5 if limits().line_breaks => '\r',
            6 => '\u{3000}',
            7 => u.arbitrary::<char>()?,
            _ => char::from(*u.choose(NAME_CHARS)?),
        };
        if !limits().line_breaks && matches!(c, '\n' | '\r') {
            continue;
        }
        s.push(c);
    }
    Ok(s)
}

fn float(u: &mut Unstructured) -> Result<f64> {
    Ok(match u.int_in_range(0..=7)? {
        0 => f64::NAN,
        1 => f64::INFINITY,
        2 => f64::NEG_INFINITY,
        3 => -0.0,
        4 => -1.0e99,
        _ => u.arbitrary::<f64>()?,
    })
}

fn cell(u: &mut Unstructured) -> Result<Cell> {
    Ok(match u.int_in_range(0..=5)? {
        0..=2 => Cell::F(float(u)?),
        3 | 4 => Cell::I(u.arbitrary()?),
        _ => Cell::S(string(u)?),
    })
}

fn table(u: &mut Unstructured) -> Result<(Table, bool)> {
    let mut t = Table::default();
    for _ in 0..u.int_in_range(0..=6)? {
        t.header.push((name(u)?, cell(u)?));
    }
    let nc = u.int_in_range(0..=6)?;
    for _ in 0..nc {
        t.columns.push(name(u)?);
    }
    for _ in 0..u.int_in_range(0..=6)? {
        t.rows
            .push((0..nc).map(|_| cell(u)).collect::<Result<_>>()?);
    }
    let ragged = !t.rows.is_empty() && u.ratio(1, 16)?;
    if ragged {
        let k = u.int_in_range(0..=t.rows.len() - 1)?;
        if u.arbitrary()? || t.rows[k].is_empty() {
            t.rows[k].push(Cell::I(0));
        } else {
            t.rows[k].pop();
        }
    }
    Ok((t, ragged))
}

/// How a MESA token must read for `c`.
fn check_mesa_token(tok: &str, c: &Cell, where_: &str) {
    match c {
        Cell::F(v) => {
            let want = if v.is_finite() { *v } else { -1.0e99 };
            match tok.replace(['d', 'D'], "e").parse::<f64>() {
                Ok(x) => assert!(same_bits(x, want), "{where_}: {tok} reads {x}, wrote {v}"),
                Err(_) => panic!("{where_}: float {v} written as {tok:?}"),
            }
        }
        Cell::I(i) => assert_eq!(tok, i.to_string(), "{where_}: integer"),
        Cell::S(s) => {
            let want = format!("\"{}\"", s.replace(char::is_whitespace, "_"));
            assert_eq!(tok, want, "{where_}: string {s:?}");
        }
    }
}

fn tokens(line: Option<&str>, what: &str) -> Vec<String> {
    match line {
        Some(l) => l.split_whitespace().map(str::to_string).collect(),
        None => panic!("MESA text ends before the {what} line"),
    }
}

fn read_back_mesa(t: &Table, text: &str) {
    assert!(
        text.ends_with('\n'),
        "MESA text does not end with a newline"
    );
    let mut lines = text.lines();
    let numbers = |n: usize| (1..=n).map(|i| i.to_string()).collect::<Vec<_>>();
    let names = |v: &mut dyn Iterator<Item = &String>| v.cloned().collect::<Vec<_>>();
    assert_eq!(
        tokens(lines.next(), "header numbers"),
        numbers(t.header.len()),
        "line 1"
    );
    assert_eq!(
        tokens(lines.next(), "header names"),
        names(&mut t.header.iter().map(|(n, _)| n)),
        "line 2"
    );
    let values = tokens(lines.next(), "header values");
    assert_eq!(values.len(), t.header.len(), "line 3: {values:?}");
    for (tok, (n, c)) in values.iter().zip(&t.header) {
        check_mesa_token(tok, c, &format!("header {n}"));
    }
    assert_eq!(lines.next(), Some(""), "line 4 must be blank");
    assert_eq!(
        tokens(lines.next(), "column numbers"),
        numbers(t.columns.len()),
        "line 5"
    );
    assert_eq!(
        tokens(lines.next(), "column names"),
        names(&mut t.columns.iter()),
        "line 6"
    );
    for (k, r) in t.rows.iter().enumerate() {
        let toks = tokens(lines.next(), "data");
        assert_eq!(toks.len(), r.len(), "row {k}: {toks:?}");
        for (j, (tok, c)) in toks.iter().zip(r).enumerate() {
            check_mesa_token(tok, c, &format!("row {k} column {j}"));
        }
    }
    assert_eq!(lines.next(), None, "text after the last row");
}

/// One CSV field (RFC 4180): its text and whether it was quoted. Stops before `,` or `\n`.
fn csv_field(s: &mut std::iter::Peekable<std::str::Chars>) -> (String, bool) {
    let mut out = String::new();
    if s.peek() == Some(&'"') {
        s.next();
        loop {
            match s.next() {
                Some('"') if s.peek() == Some(&'"') => {
                    s.next();
                    out.push('"');
                }
                Some('"') => break,
                Some(c) => out.push(c),
                None => panic!("CSV: unterminated quoted field {out:?}"),
            }
        }
        assert!(
            matches!(s.peek(), None | Some(',') | Some('\n')),
            "CSV: text after a closing quote"
        );
        return (out, true);
    }
    while let Some(&c) = s.peek() {
        match c {
            ',' | '\n' => break,
            '"' => panic!("CSV: quote inside an unquoted field {out:?}"),
            '\r' => panic!("CSV: carriage return in an unquoted field {out:?}"),
            _ => {
                out.push(c);
                s.next();
            }
        }
    }
    (out, false)
}

fn csv_record(s: &mut std::iter::Peekable<std::str::Chars>, what: &str) -> Vec<(String, bool)> {
    let mut fields = vec![csv_field(s)];
    loop {
        match s.next() {
            Some(',') => fields.push(csv_field(s)),
            Some('\n') => return fields,
            _ => panic!("CSV: {what} does not end with a newline"),
        }
    }
}

fn check_csv_field(f: &(String, bool), c: &Cell, where_: &str) {
    let (text, quoted) = f;
    match c {
        Cell::F(v) if v.is_finite() => {
            assert!(!quoted, "{where_}: quoted number");
            match text.parse::<f64>() {
                Ok(x) => assert!(same_bits(x, *v), "{where_}: {text} reads {x}, wrote {v}"),
                Err(_) => panic!("{where_}: float {v} written as {text:?}"),
            }
        }
        Cell::F(_) => assert_eq!(text, "NaN", "{where_}: non-finite"),
        Cell::I(i) => assert_eq!(text, &i.to_string(), "{where_}: integer"),
        Cell::S(s) => assert_eq!(text, s, "{where_}: string"),
    }
}

fn read_back_csv(t: &Table, text: &str) {
    let mut s = text.chars().peekable();
    for (n, c) in &t.header {
        let prefix = format!("# {n} = ");
        for want in prefix.chars() {
            assert_eq!(s.next(), Some(want), "CSV header line of {n}");
        }
        let f = csv_field(&mut s);
        assert_eq!(
            s.next(),
            Some('\n'),
            "CSV header line of {n}: text after the value"
        );
        check_csv_field(&f, c, &format!("header {n}"));
    }
    let names = csv_record(&mut s, "the column line");
    if t.columns.is_empty() {
        assert_eq!(names, vec![(String::new(), false)]);
    } else {
        let got: Vec<&str> = names.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(got, t.columns, "CSV column line");
    }
    for (k, r) in t.rows.iter().enumerate() {
        let f = csv_record(&mut s, "a row");
        if r.is_empty() {
            assert_eq!(f, vec![(String::new(), false)], "row {k}");
            continue;
        }
        assert_eq!(f.len(), r.len(), "row {k}: {f:?}");
        for (j, (f, c)) in f.iter().zip(r).enumerate() {
            check_csv_field(f, c, &format!("row {k} column {j}"));
        }
    }
    assert_eq!(s.next(), None, "CSV text after the last row");
}

fuzz_target!(|data: &[u8]| {
    let mut u = Unstructured::new(data);
    let Ok((t, ragged)) = table(&mut u) else {
        return;
    };
    let mesa = t.to_mesa_string();
    let csv = t.to_csv_string();
    if ragged {
        assert!(mesa.is_err(), "ragged table written as MESA");
        assert!(csv.is_err(), "ragged table written as CSV");
        let _ = mesa.map_err(|e| e.to_string());
        return;
    }
    let (text, non_finite) = match mesa {
        Ok(x) => x,
        Err(e) => panic!("rectangular table refused: {e}"),
    };
    let want_nf = t
        .header
        .iter()
        .map(|(_, c)| c)
        .chain(t.rows.iter().flatten())
        .filter(|c| matches!(c, Cell::F(v) if !v.is_finite()))
        .count();
    assert_eq!(non_finite, want_nf, "non-finite count");
    if std::env::var_os("KELVIN_FUZZ_DEBUG").is_some() {
        eprintln!("{t:#?}\n--- MESA ---\n{text}\n--- CSV ---\n{csv:?}");
    }
    read_back_mesa(&t, &text);
    match csv {
        Ok(text) => read_back_csv(&t, &text),
        Err(e) => panic!("rectangular table refused as CSV: {e}"),
    }
});
