//! Every relative link in the repository's Markdown resolves: to a file or folder inside the repository (a link
//! that leaves it, e.g. into a sibling checkout, is broken for every user's clone), and every `#anchor` to a
//! heading of the target file (GitHub's slug) or an explicit `id`/`name` there.

use std::collections::HashSet;
use std::path::{Component, Path, PathBuf};

/// Folders that are not the repository's documentation (build outputs, environments, local runs).
const SKIPPED: [&str; 6] = ["target", ".git", ".venv", "runs", "node_modules", "cortex-m/target"];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("xtask/ is inside the repository").to_path_buf()
}

fn markdown_files(dir: &Path, root: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        let rel = p.strip_prefix(root).unwrap().to_string_lossy().replace('\\', "/");
        if p.is_dir() {
            let name = p.file_name().unwrap().to_string_lossy();
            if !SKIPPED.iter().any(|s| *s == name || rel.ends_with(s)) {
                markdown_files(&p, root, out);
            }
        } else if rel.ends_with(".md") {
            out.push(p);
        }
    }
}

/// The text without fenced code blocks, and without inline code spans unless `keep_code` (then only their
/// backticks go, as in a heading's anchor). Links in code are examples, not links.
fn prose(text: &str, keep_code: bool) -> String {
    let mut out = String::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            out.push('\n');
            continue;
        }
        if fenced {
            out.push('\n');
            continue;
        }
        let mut in_code = false;
        for c in line.chars() {
            if c == '`' {
                in_code = !in_code;
            } else if !in_code || keep_code {
                out.push(c);
            }
        }
        out.push('\n');
    }
    out
}

/// The targets of inline links `[text](target)` and images `![alt](target)`, with their line numbers.
fn links(text: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (n, line) in prose(text, false).lines().enumerate() {
        let b = line.as_bytes();
        let mut i = 0;
        while let Some(at) = line[i..].find("](") {
            let start = i + at + 2;
            let mut depth = 0usize;
            let mut end = start;
            while end < b.len() {
                match b[end] {
                    b'(' => depth += 1,
                    b')' if depth == 0 => break,
                    b')' => depth -= 1,
                    _ => {}
                }
                end += 1;
            }
            let target = line[start..end].split_whitespace().next().unwrap_or("").to_string();
            out.push((n + 1, target));
            i = end.min(b.len());
        }
    }
    out
}

/// GitHub's anchor for a heading: lower case, punctuation dropped (letters, digits, `-`, `_` and spaces kept),
/// spaces to `-`.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| c.is_alphanumeric() || *c == '-' || *c == '_' || *c == ' ')
        .map(|c| if c == ' ' { '-' } else { c })
        .collect()
}

/// Every anchor a Markdown file offers: heading slugs (repeats numbered `-1`, `-2`, … as GitHub does) and
/// explicit `id="…"` / `name="…"` attributes.
fn anchors(text: &str) -> HashSet<String> {
    let mut out = HashSet::new();
    let mut seen = std::collections::HashMap::<String, usize>::new();
    for line in prose(text, true).lines() {
        let t = line.trim_start();
        if t.starts_with('#') {
            let heading = t.trim_start_matches('#');
            if heading.starts_with(' ') {
                let s = slug(heading);
                let k = seen.entry(s.clone()).or_insert(0);
                out.insert(if *k == 0 { s.clone() } else { format!("{s}-{k}") });
                *k += 1;
            }
        }
    }
    for attr in ["id=\"", "name=\""] {
        for (at, _) in text.match_indices(attr) {
            let rest = &text[at + attr.len()..];
            if let Some(end) = rest.find('"') {
                out.insert(rest[..end].to_string());
            }
        }
    }
    out
}

/// `path` with `.` and `..` folded away (without touching the file system); `None` when it climbs above `/`.
fn normalise(path: &Path) -> Option<PathBuf> {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            Component::ParentDir => {
                if !out.pop() {
                    return None;
                }
            }
            Component::CurDir => {}
            other => out.push(other),
        }
    }
    Some(out)
}

/// What is wrong with the link `target` in `file`, if anything.
fn check(root: &Path, file: &Path, target: &str) -> Option<String> {
    if target.is_empty() || target.contains("://") || target.starts_with("mailto:") {
        return None;
    }
    let (path, anchor) = match target.split_once('#') {
        Some((p, a)) => (p, Some(a)),
        None => (target, None),
    };
    let resolved = if path.is_empty() {
        file.to_path_buf()
    } else {
        match normalise(&file.parent().unwrap().join(path)) {
            Some(p) => p,
            None => return Some("climbs above the file system's root".into()),
        }
    };
    if !resolved.starts_with(root) {
        return Some(format!("points outside the repository ({})", resolved.display()));
    }
    if !resolved.exists() {
        return Some(format!("{} does not exist", resolved.strip_prefix(root).unwrap().display()));
    }
    if let Some(a) = anchor.filter(|a| !a.is_empty()) {
        if resolved.extension().is_some_and(|e| e == "md") {
            let text = std::fs::read_to_string(&resolved).unwrap();
            if !anchors(&text).contains(a) {
                return Some(format!("no heading or id #{a} in {}", resolved.strip_prefix(root).unwrap().display()));
            }
        }
    }
    None
}

fn broken_links(root: &Path) -> (usize, Vec<String>) {
    let mut files = Vec::new();
    markdown_files(root, root, &mut files);
    let (mut count, mut broken) = (0, Vec::new());
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for (line, target) in links(&text) {
            count += 1;
            if let Some(why) = check(root, f, &target) {
                broken.push(format!("{}:{line}: ({target}) {why}", f.strip_prefix(root).unwrap().display()));
            }
        }
    }
    (count, broken)
}

#[test]
fn every_relative_link_in_the_markdown_resolves_inside_the_repository() {
    let (count, broken) = broken_links(&root());
    assert!(count > 50, "only {count} links found: is the link parser broken?");
    assert!(broken.is_empty(), "{} broken links:\n{}", broken.len(), broken.join("\n"));
}

#[test]
fn the_checker_catches_a_missing_file_a_missing_anchor_and_a_link_outside() {
    let dir = std::env::temp_dir().join(format!("doc-links-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("docs")).unwrap();
    std::fs::write(
        dir.join("docs/a.md"),
        "# A title, with punctuation!\n\n## Twice\n\n## Twice\n\n## The crate (`gen/`)\n\n<a id=\"explicit\"></a>\n\
         [ok](b.md) [ok](b.md#section-two) [ok](#a-title-with-punctuation) [ok](#twice-1) [ok](#explicit)\n\
         [ok](#the-crate-gen)\n\
         [ok](https://example.org/x) `[not a link](nowhere.md)`\n\
         [missing](c.md) [no anchor](b.md#nope) [outside](../../elsewhere/spec.md) ![img](img.png)\n\
         ```\n[in a fence](fenced.md)\n```\n",
    )
    .unwrap();
    std::fs::write(dir.join("docs/b.md"), "# B\n\n## Section two\n").unwrap();
    let (count, broken) = broken_links(&dir);
    assert_eq!(count, 11, "{broken:?}");
    assert_eq!(broken.len(), 4, "{broken:#?}");
    for (k, what) in
        ["c.md does not exist", "no heading or id #nope", "points outside", "img.png does not exist"].iter().enumerate()
    {
        assert!(broken[k].contains(what), "{}: expected {what:?}", broken[k]);
    }
    let _ = std::fs::remove_dir_all(&dir);
}
