//! A [`Function`] as straight-line Rust: one `let` per live operation, no loops, no heap, no
//! panics (constant indices into fixed-size arrays). `f64` uses `libm` for `sin`, `cos`, `sqrt`; `f32` uses the
//! generated crate's own f32-only `trig` module for `sin`, `cos` (libm's f32 trig computes in f64, which is
//! soft-float on an FPU without double precision, e.g. a Cortex-M4F) and `libm::sqrtf`.

use super::fusion::{fusions, MulAdd};
use super::schedule::{parts as split_parts, schedule};
use crate::symbolic::{Function, Node, NodeId};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// The number type of an emitted module.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// `f64`, `libm::{sincos, sin, cos, sqrt}`.
    F64,
    /// `f32`, `crate::trig::{sincos_f32, sin_f32, cos_f32}` and `libm::sqrtf`; constants rounded to the
    /// nearest `f32`.
    F32,
    /// `wide::f64x4`: four environments per value, one per SIMD lane (structure of arrays).
    F64x4,
    /// `wide::f32x8`: eight environments per value, one per SIMD lane.
    F32x8,
}

impl Precision {
    /// Every precision the crate emits, in order. (`F64x4` is supported by the emitter but not emitted:
    /// it would add another ~40 s to the crate's build for a lane type nobody uses yet.)
    pub const ALL: [Precision; 3] = [Precision::F64, Precision::F32, Precision::F32x8];

    /// The module name: `f64`, `f32`, `f64x4`, `f32x8`.
    pub fn type_name(&self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
            Precision::F64x4 => "f64x4",
            Precision::F32x8 => "f32x8",
        }
    }
    /// Whether values are SIMD lanes (`wide`).
    pub fn is_simd(&self) -> bool {
        matches!(self, Precision::F64x4 | Precision::F32x8)
    }
    /// The scalar of one lane.
    pub fn scalar(&self) -> Precision {
        match self {
            Precision::F64 | Precision::F64x4 => Precision::F64,
            Precision::F32 | Precision::F32x8 => Precision::F32,
        }
    }
    /// The Rust type of a value.
    pub fn type_tokens(&self) -> TokenStream {
        let name = ident(self.type_name());
        if self.is_simd() {
            quote!(wide::#name)
        } else {
            quote!(#name)
        }
    }
    fn literal(&self, x: f64) -> TokenStream {
        let lit = match self.scalar() {
            Precision::F64 => Literal::f64_suffixed(x.abs()),
            _ => Literal::f32_suffixed((x as f32).abs()),
        };
        let lit = if x.is_sign_negative() { quote!((-#lit)) } else { quote!(#lit) };
        if self.is_simd() {
            let t = self.type_tokens();
            quote!(#t::splat(#lit))
        } else {
            lit
        }
    }
    /// `sin`, `cos` or `sqrt` of `a`.
    fn unary(&self, f: &str, a: TokenStream) -> TokenStream {
        if self.is_simd() {
            let m = ident(f);
            return quote!(#a.#m());
        }
        match (self, f) {
            (Precision::F64, _) => {
                let name = ident(f);
                quote!(libm::#name(#a))
            }
            (_, "sin" | "cos") => {
                let name = ident(&format!("{f}_f32"));
                quote!(crate::trig::#name(#a))
            }
            _ => {
                let name = ident(&format!("{f}f"));
                quote!(libm::#name(#a))
            }
        }
    }
    /// `a·b + c` through the generated crate's `mul_add` module: `product + c` by default (`product`
    /// is the variable holding `a·b`), fused from `a`, `b`, `c` with its feature `fma`.
    fn mul_add(&self, product: TokenStream, a: TokenStream, b: TokenStream, c: TokenStream) -> TokenStream {
        let name = ident(self.type_name());
        quote!(crate::mul_add::#name(#product, #a, #b, #c))
    }
    /// `(sin a, cos a)` from one argument reduction.
    fn sincos(&self, a: TokenStream) -> TokenStream {
        match self {
            Precision::F64 => quote!(libm::sincos(#a)),
            Precision::F32 => quote!(crate::trig::sincos_f32(#a)),
            _ => quote!(#a.sin_cos()),
        }
    }
}

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

/// The expression that reads node `id` where it is used: a literal, an input element or a variable.
fn operand(f: &Function, id: NodeId, p: Precision) -> TokenStream {
    match f.graph.node(id) {
        Node::Const(bits) => p.literal(f64::from_bits(bits)),
        Node::Input { arg, index } => {
            let name = ident(&f.inputs[arg as usize].0);
            let index = Literal::usize_unsuffixed(index as usize);
            quote!(#name[#index])
        }
        _ => {
            let v = ident(&format!("x{id}"));
            quote!(#v)
        }
    }
}

/// Largest number of statements (emitted operations) in one emitted scalar (`f64`, `f32`) Rust
/// function. Longer functions are split into `#[inline(never)]` parts; each part returns, as an
/// array, the values later parts read (an array built from its elements, so nothing is zero-filled
/// first), and each cut is placed where few values are live across it ([`super::schedule::parts`]).
///
/// Measured on the humanoid (callgrind, x86-64-v3, `fma`): the hand-over between parts is a store
/// and a load per carried value (A_G split in two at 1 500 carried 272 values, ~30 % of its stack
/// traffic), so splitting costs instructions: unsplit against 1 500 per part, A_G 4 826 vs 5 323,
/// Ȧ_G 11 729 vs 13 532, ABA 9 265 vs 10 945 per call. The humanoid's largest function (the fused
/// A_G + Ȧ_G, ~6 500 statements) stays whole at this limit. For x86 without AVX the functions
/// are emitted in parts as well (see [`function_item`]), so the default `x86_64` build compiles
/// those.
pub const MAX_STATEMENTS_PER_PART: usize = 8000;

/// The same for x86 targets without AVX (see [`function_item`]).
pub const MAX_STATEMENTS_PER_PART_SSE: usize = 1500;

/// The same for the SIMD lane types (`f32x8`, `f64x4`). Measured (load 6–7 on the 2-core VM): 8 000
/// here made the AVX2 batch (x86-64-v3, `fma`) ~9 % faster (A_G + Ȧ_G, 852 → 779 ns per environment) but
/// the clean `--features simd` build for the default target (SSE2: every `f32x8` is two registers)
/// 63 → 100 s, so the SIMD code keeps parts of 1 500.
pub const MAX_STATEMENTS_PER_PART_SIMD: usize = 1500;

/// Variables declared by one `let` (a tuple pattern) in the emitted functions.
const DECLARATIONS_PER_LET: usize = 256;

/// The Rust expression of one operation node, or of the multiply-add it is emitted as.
fn expression(f: &Function, node: Node, fused: Option<MulAdd>, keep_products: bool, p: Precision) -> TokenStream {
    let o = |a: NodeId| operand(f, a, p);
    if let Some(m) = fused {
        let (a, b, c) = (o(m.a), o(m.b), o(m.c));
        let a = if m.negate_product { quote!(-#a) } else { a };
        let product = match (keep_products, m.negate_product) {
            (true, false) => o(m.product),
            (true, true) => {
                let product = o(m.product);
                quote!(-#product)
            }
            (false, _) => quote!(#a * #b),
        };
        let c = if m.negate_addend { quote!(-#c) } else { c };
        return p.mul_add(product, a, b, c);
    }
    match node {
        Node::Neg(a) => {
            let a = o(a);
            quote!(-#a)
        }
        Node::Sin(a) | Node::Cos(a) | Node::Sqrt(a) => {
            let name = match node {
                Node::Sin(_) => "sin",
                Node::Cos(_) => "cos",
                _ => "sqrt",
            };
            p.unary(name, o(a))
        }
        Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
            let (a, b) = (o(a), o(b));
            match node {
                Node::Add(..) => quote!(#a + #b),
                Node::Sub(..) => quote!(#a - #b),
                Node::Mul(..) => quote!(#a * #b),
                _ => quote!(#a / #b),
            }
        }
        Node::Const(_) | Node::Input { .. } => operand(f, 0, p),
    }
}

fn is_operation(node: &Node) -> bool {
    !matches!(node, Node::Const(_) | Node::Input { .. })
}

/// The statement writing output element `k` of `out`.
fn output_write(out: &crate::symbolic::Output, k: usize, value: TokenStream) -> TokenStream {
    let name = ident(&out.name);
    if out.is_matrix {
        let (r, c) = (Literal::usize_unsuffixed(k / out.cols), Literal::usize_unsuffixed(k % out.cols));
        quote!(#name[#r][#c] = #value;)
    } else {
        let k = Literal::usize_unsuffixed(k);
        quote!(#name[#k] = #value;)
    }
}

/// The function as Rust items: the public function and, when it is long, its parts.
///
/// A scalar function longer than [`MAX_STATEMENTS_PER_PART_SSE`] is emitted once, in parts of that size, and
/// the target decides how they are compiled: for x86 without AVX (the default `x86_64` target: 16 registers and
/// two-operand SSE instructions, where LLVM spills more in the long functions) each part stays a function of
/// its own (`#[inline(never)]`); for every other target (x86 with AVX, Arm, …) every part is inlined
/// (`#[inline(always)]`), so the compiler sees the function whole and keeps the values the parts hand on in
/// registers. Functions longer than [`MAX_STATEMENTS_PER_PART`] keep their parts on every target. Measured
/// (callgrind, instructions per call, humanoid) when both variants were emitted as separate copies: default
/// x86-64 target, whole Ȧ_G 20 231 against 17 662 in parts, the fused A_G + Ȧ_G 22 494 against 20 692, A_G
/// 6 830 against 6 585; `-C target-cpu=x86-64-v3` and `fma` the other way round (A_G 4 632 whole against 5 355
/// in parts, Ȧ_G 12 505 against 13 501, ABA 9 311 against 10 820). The inlined parts match the whole copy:
/// see `docs/codegen.md`.
pub fn function_item(f: &Function, p: Precision) -> TokenStream {
    if p.is_simd() {
        return split_item(f, p, MAX_STATEMENTS_PER_PART_SIMD, false, PartInlining::Never);
    }
    let inlining =
        if statement_count(f) <= MAX_STATEMENTS_PER_PART { PartInlining::UnlessSse } else { PartInlining::Never };
    split_item(f, p, MAX_STATEMENTS_PER_PART_SSE, true, inlining)
}

/// How the parts of a split function are compiled.
#[derive(Clone, Copy, PartialEq, Eq)]
enum PartInlining {
    /// Each part a function of its own on every target.
    Never,
    /// Parts of their own on x86 without AVX, inlined into the public function everywhere else.
    UnlessSse,
}

/// The number of statements (emitted operations) of `f` unsplit.
fn statement_count(f: &Function) -> usize {
    let live = f.live();
    let fusion = fusions(f, &live, false);
    schedule(f, &live, &fusion).len()
}

/// [`function_item`] with at most `max_per_part` statements per emitted function; `keep_products`:
/// see [`super::fusion::fusions`]; `inlining`: how the parts are compiled.
fn split_item(
    f: &Function,
    p: Precision,
    max_per_part: usize,
    keep_products: bool,
    inlining: PartInlining,
) -> TokenStream {
    let t = p.type_tokens();
    let live = f.live();
    let nodes = f.graph.nodes();
    let fusion = fusions(f, &live, keep_products);
    let operations = schedule(f, &live, &fusion);
    let part_of_position = split_parts(f, &fusion, &operations, max_per_part);
    let parts = part_of_position.last().map_or(1, |p| p + 1);
    let mut part_of = vec![usize::MAX; nodes.len()];
    for (k, &i) in operations.iter().enumerate() {
        part_of[i] = part_of_position[k];
    }
    // sin and cos of the same angle come from one `sincos` call (one argument reduction), emitted
    // where the first of the two is; the second lives in the same part.
    let mut trig_of: std::collections::HashMap<NodeId, (Option<usize>, Option<usize>)> = Default::default();
    for &i in &operations {
        match nodes[i] {
            Node::Sin(a) => trig_of.entry(a).or_default().0 = Some(i),
            Node::Cos(a) => trig_of.entry(a).or_default().1 = Some(i),
            _ => {}
        }
    }
    let mut sincos_pair: std::collections::HashMap<usize, (usize, usize)> = Default::default();
    let mut second_of_pair = vec![false; nodes.len()];
    let mut position = vec![usize::MAX; nodes.len()];
    for (k, &i) in operations.iter().enumerate() {
        position[i] = k;
    }
    for (&_, &(sin, cos)) in &trig_of {
        if let (Some(s), Some(c)) = (sin, cos) {
            let (first, second) = if position[s] < position[c] { (s, c) } else { (c, s) };
            sincos_pair.insert(first, (s, c));
            second_of_pair[second] = true;
            part_of[second] = part_of[first];
        }
    }

    // Values used in a later part than their own: their last using part.
    let mut last_use = vec![usize::MAX; nodes.len()];
    for &i in &operations {
        for a in fusion.operands(f, i) {
            let a = a as usize;
            if is_operation(&nodes[a]) && part_of[a] != part_of[i] {
                last_use[a] = if last_use[a] == usize::MAX { part_of[i] } else { last_use[a].max(part_of[i]) };
            }
        }
    }
    // The values each part hands on: defined there, read by a later part (in id order).
    let mut carried: Vec<Vec<usize>> = vec![Vec::new(); parts];
    let mut carried_index = vec![usize::MAX; nodes.len()];
    for &i in &operations {
        if last_use[i] != usize::MAX {
            carried_index[i] = carried[part_of[i]].len();
            carried[part_of[i]].push(i);
        }
    }
    let mut args = Vec::new();
    let mut arg_names = Vec::new();
    for (name, _, size) in &f.inputs {
        let (name, size) = (ident(name), ident(size));
        args.push(quote!(#name: &[#t; crate::#size]));
        arg_names.push(quote!(#name));
    }
    for out in &f.outputs {
        let name = ident(&out.name);
        let cols = size_tokens(out.cols, out.size_names[1]);
        if out.is_matrix {
            let rows = size_tokens(out.rows, out.size_names[0]);
            args.push(quote!(#name: &mut [[#t; #cols]; #rows]));
        } else {
            args.push(quote!(#name: &mut [#t; #cols]));
        }
        arg_names.push(quote!(#name));
    }

    // Output elements, by the part that computes them (None: constants and inputs, written directly).
    // Each output element is written right after its value is computed, so that it does not stay
    // live to the end of the part.
    let mut writes_of_node: std::collections::HashMap<usize, Vec<TokenStream>> = Default::default();
    let mut direct_writes = Vec::new();
    for out in &f.outputs {
        for (k, &n) in out.nodes.iter().enumerate() {
            let write = output_write(out, k, operand(f, n, p));
            match part_of[n as usize] {
                usize::MAX => direct_writes.push(write),
                _ => writes_of_node.entry(n as usize).or_default().push(write),
            }
        }
    }

    let carried_name = |part: usize| ident(&format!("from_part_{part}"));
    let bodies: Vec<Vec<TokenStream>> = (0..parts)
        .map(|part| {
            // Variables are declared first, in tuples of `DECLARATIONS_PER_LET`, and assigned once
            // below: one `let` per value would nest one debug-info scope per statement, and LLVM's
            // DWARF writer recurses once per nesting level (it overflowed rustc's stack in debug
            // builds of functions of a few thousand statements). Optimised code is the same.
            let mut declared: Vec<Ident> = Vec::new();
            let mut statements = Vec::new();
            // Read the earlier parts' values this part uses.
            let mut loaded = std::collections::BTreeSet::new();
            for &i in operations.iter().filter(|&&i| part_of[i] == part) {
                for a in fusion.operands(f, i) {
                    let a = a as usize;
                    if is_operation(&nodes[a]) && part_of[a] < part && loaded.insert(a) {
                        let (var, from) = (ident(&format!("x{a}")), carried_name(part_of[a]));
                        let index = Literal::usize_unsuffixed(carried_index[a]);
                        statements.push(quote!(#var = #from[#index];));
                        declared.push(var);
                    }
                }
            }
            for &i in operations.iter().filter(|&&i| part_of[i] == part) {
                if second_of_pair[i] {
                    continue;
                }
                if let Some(&(s, c)) = sincos_pair.get(&i) {
                    let (vs, vc) = (ident(&format!("x{s}")), ident(&format!("x{c}")));
                    let Node::Sin(angle) = nodes[s] else { unreachable!("sin node") };
                    let call = p.sincos(operand(f, angle, p));
                    statements.push(quote!((#vs, #vc) = #call;));
                    declared.push(vs);
                    declared.push(vc);
                    for k in [s, c] {
                        statements.extend(writes_of_node.get(&k).into_iter().flatten().cloned());
                    }
                    continue;
                }
                let var = ident(&format!("x{i}"));
                let expr = expression(f, nodes[i], fusion.mul_add[i], fusion.keep_products, p);
                statements.push(quote!(#var = #expr;));
                declared.push(var);
                statements.extend(writes_of_node.get(&i).into_iter().flatten().cloned());
            }
            let mut body: Vec<TokenStream> = declared
                .chunks(DECLARATIONS_PER_LET)
                .map(|names| {
                    let types = names.iter().map(|_| t.clone());
                    if names.len() == 1 {
                        quote!(let #(#names)*: #t;)
                    } else {
                        quote!(let (#(#names),*): (#(#types),*);)
                    }
                })
                .collect();
            body.extend(statements);
            if !carried[part].is_empty() {
                let values = carried[part].iter().map(|&i| ident(&format!("x{i}")));
                body.push(quote!([#(#values),*]));
            }
            body
        })
        .collect();

    let name = ident(&f.name);
    let counts = f.op_counts();
    let doc =
        format!(
        "{}\n\nGenerated straight-line code: {} operations ({} add/sub, {} mul, {} div, {} neg, {} sin/cos, {} sqrt), \
         {} of them as multiply-adds `a·b ± c` (fused, one rounding, with the crate feature `fma`).",
        f.doc, counts.total(), counts.add, counts.mul, counts.div, counts.neg, counts.trig, counts.sqrt,
        fusion.count()
    );
    let doc_lines = doc.lines().map(|l| format!(" {l}"));
    if parts == 1 {
        let body = &bodies[0];
        return quote! {
            #(#[doc = #doc_lines])*
            pub fn #name(#(#args),*) {
                #(#body)*
                #(#direct_writes)*
            }
        };
    }
    let part_names: Vec<Ident> = (0..parts).map(|k| ident(&format!("{}_part_{k}", f.name))).collect();
    let part_items = (0..parts).map(|k| {
        let part = &part_names[k];
        let body = &bodies[k];
        let len = Literal::usize_unsuffixed(carried[k].len());
        // Only the earlier parts that hand values on (a part can hand on nothing: a cut where no
        // value is live across it).
        let inputs = (0..k).filter(|&j| !carried[j].is_empty()).map(|j| {
            let (from, len) = (carried_name(j), Literal::usize_unsuffixed(carried[j].len()));
            quote!(#from: &[#t; #len])
        });
        let returns = (!carried[k].is_empty()).then(|| quote!(-> [#t; #len]));
        let attributes = match inlining {
            PartInlining::Never => quote!(#[inline(never)]),
            PartInlining::UnlessSse => quote! {
                #[cfg_attr(all(any(target_arch = "x86", target_arch = "x86_64"), not(target_feature = "avx")), inline(never))]
                #[cfg_attr(not(all(any(target_arch = "x86", target_arch = "x86_64"), not(target_feature = "avx"))), inline(always))]
            },
        };
        quote! {
            #attributes
            #[allow(unused_variables)]
            fn #part(#(#args),*, #(#inputs),*) #returns {
                #(#body)*
            }
        }
    });
    let calls = (0..parts).map(|k| {
        let (part, result) = (&part_names[k], carried_name(k));
        let earlier = (0..k).filter(|&j| !carried[j].is_empty()).map(|j| {
            let from = carried_name(j);
            quote!(&#from)
        });
        if carried[k].is_empty() {
            quote!(#part(#(#arg_names),*, #(#earlier),*);)
        } else {
            quote!(let #result = #part(#(#arg_names),*, #(#earlier),*);)
        }
    });
    quote! {
        #(#[doc = #doc_lines])*
        pub fn #name(#(#args),*) {
            #(#calls)*
            #(#direct_writes)*
        }
        #(#part_items)*
    }
}

/// The size as the crate's constant where the output names one (`crate::NV`), else the number.
fn size_tokens(n: usize, name: Option<&str>) -> TokenStream {
    match name {
        Some(name) => {
            let name = ident(name);
            quote!(crate::#name)
        }
        None => {
            let n = Literal::usize_unsuffixed(n);
            quote!(#n)
        }
    }
}

/// A whole source file holding one function, formatted by prettyplease.
pub fn function_file(f: &Function, p: Precision) -> String {
    let item = function_item(f, p);
    let file = quote! {
        //! Generated by `cargo xtask codegen`; do not edit.
        #item
    };
    let parsed: syn::File = syn::parse2(file).expect("the emitter produces valid Rust");
    compact_declarations(&prettyplease::unparse(&parsed))
}

/// prettyplease writes a tuple declaration one element per line (`let (\n x1,\n …): (\n f64,\n …);`):
/// joined here into lines of at most 100 characters, which keeps the files a third of the size.
fn compact_declarations(source: &str) -> String {
    let mut out = String::with_capacity(source.len());
    let mut lines = source.lines().peekable();
    while let Some(line) = lines.next() {
        let indent = &line[..line.len() - line.trim_start().len()];
        if line.trim_start() != "let (" {
            out.push_str(line);
            out.push('\n');
            continue;
        }
        // Items up to `): (`, then types up to `);`.
        let mut names = Vec::new();
        let mut types = Vec::new();
        let mut in_types = false;
        for item in lines.by_ref() {
            match item.trim() {
                "): (" => in_types = true,
                ");" => break,
                // Short type lists stay on the closing line: `): (f64, f64, …);`.
                x if !in_types && x.starts_with("): (") && x.ends_with(");") => {
                    let inner = &x["): (".len()..x.len() - ");".len()];
                    types.extend(inner.split(',').map(|t| t.trim().to_string()).filter(|t| !t.is_empty()));
                    break;
                }
                x if in_types => types.push(x.trim_end_matches(',').to_string()),
                x => names.push(x.trim_end_matches(',').to_string()),
            }
        }
        let wrap = |items: &[String], open: &str, close: &str, out: &mut String| {
            let mut current = format!("{indent}{open}");
            for (k, item) in items.iter().enumerate() {
                let piece = if k + 1 < items.len() { format!("{item}, ") } else { item.clone() };
                if current.len() + piece.len() > 100 && current.trim() != open.trim() {
                    out.push_str(current.trim_end());
                    out.push('\n');
                    current = format!("{indent}    ");
                }
                current.push_str(&piece);
            }
            current.push_str(close);
            out.push_str(&current);
            out.push('\n');
        };
        wrap(&names, "let (", "): (", &mut out);
        wrap(&types, "    ", ");", &mut out);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::compact_declarations;

    #[test]
    fn declarations_are_joined_in_both_of_prettypleases_layouts() {
        let long = "fn f() {\n    let (\n        x1,\n        x2,\n    ): (\n        f64,\n        f64,\n    );\n    x1 = 1.0;\n}\n";
        assert_eq!(compact_declarations(long), "fn f() {\n    let (x1, x2): (\n        f64, f64);\n    x1 = 1.0;\n}\n");
        let short = "fn f() {\n    let (\n        x1,\n        x2,\n    ): (f32, f32);\n    x2 = 2.0;\n}\n";
        assert_eq!(
            compact_declarations(short),
            "fn f() {\n    let (x1, x2): (\n        f32, f32);\n    x2 = 2.0;\n}\n"
        );
    }
}
