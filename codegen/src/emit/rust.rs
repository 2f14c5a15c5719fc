//! A [`Function`] as straight-line Rust: one `let` per live operation, no loops, no heap, no
//! panics (constant indices into fixed-size arrays). `f64` uses `libm` for `sin`, `cos`, `sqrt`; `f32` uses the
//! generated crate's own f32-only `trig` module for `sin`, `cos` (libm's f32 trig computes in f64, which is
//! soft-float on an FPU without double precision, e.g. a Cortex-M4F) and `libm::sqrtf`.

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
        let lit = if x.is_sign_negative() {
            quote!((-#lit))
        } else {
            quote!(#lit)
        };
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

/// Largest number of operations in one emitted Rust function. Longer functions are split into
/// `#[inline(never)]` parts; each part returns, as an array, the values later parts read (an array
/// built from its elements, so nothing is zero-filled first). Measured: rustc's stack overflows on ~10 000-statement
/// functions in debug builds, and optimisation time grows faster than linearly with function size.
pub const MAX_OPERATIONS_PER_PART: usize = 1500;

/// The Rust expression of one operation node.
fn expression(f: &Function, node: Node, p: Precision) -> TokenStream {
    let o = |a: NodeId| operand(f, a, p);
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
        let (r, c) = (
            Literal::usize_unsuffixed(k / out.cols),
            Literal::usize_unsuffixed(k % out.cols),
        );
        quote!(#name[#r][#c] = #value;)
    } else {
        let k = Literal::usize_unsuffixed(k);
        quote!(#name[#k] = #value;)
    }
}

/// The function as Rust items: the public function and, when it is long, its parts.
pub fn function_item(f: &Function, p: Precision) -> TokenStream {
    let t = p.type_tokens();
    let live = f.live();
    let nodes = f.graph.nodes();
    // Creation order (the algorithm's order). Measured with callgrind on the humanoid: a depth-first
    // schedule from the outputs executes 4–12 % more instructions (A_G 7232 vs 6483, ABA 18071 vs
    // 16428 per call), so the graph's own order is kept.
    let operations: Vec<usize> = (0..nodes.len())
        .filter(|&i| live[i] && is_operation(&nodes[i]))
        .collect();
    let parts = operations.len().div_ceil(MAX_OPERATIONS_PER_PART).max(1);
    let part_size = operations.len().div_ceil(parts).max(1);
    let mut part_of = vec![usize::MAX; nodes.len()];
    for (k, &i) in operations.iter().enumerate() {
        part_of[i] = k / part_size;
    }
    // sin and cos of the same angle come from one `sincos` call (one argument reduction), emitted
    // where the first of the two is; the second lives in the same part.
    let mut trig_of: std::collections::HashMap<NodeId, (Option<usize>, Option<usize>)> =
        Default::default();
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
            let (first, second) = if position[s] < position[c] {
                (s, c)
            } else {
                (c, s)
            };
            sincos_pair.insert(first, (s, c));
            second_of_pair[second] = true;
            part_of[second] = part_of[first];
        }
    }

    // Values used in a later part than their own: their last using part.
    let mut last_use = vec![usize::MAX; nodes.len()];
    for &i in &operations {
        for a in nodes[i].operands() {
            let a = a as usize;
            if is_operation(&nodes[a]) && part_of[a] != part_of[i] {
                last_use[a] = if last_use[a] == usize::MAX {
                    part_of[i]
                } else {
                    last_use[a].max(part_of[i])
                };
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
        let cols = size_tokens(out.cols, f);
        if out.is_matrix {
            let rows = size_tokens(out.rows, f);
            args.push(quote!(#name: &mut [[#t; #cols]; #rows]));
        } else {
            args.push(quote!(#name: &mut [#t; #cols]));
        }
        arg_names.push(quote!(#name));
    }

    // Output elements, by the part that computes them (None: constants and inputs, written directly).
    let mut writes_of_part: Vec<Vec<TokenStream>> = vec![Vec::new(); parts];
    let mut direct_writes = Vec::new();
    for out in &f.outputs {
        for (k, &n) in out.nodes.iter().enumerate() {
            let write = output_write(out, k, operand(f, n, p));
            match part_of[n as usize] {
                usize::MAX => direct_writes.push(write),
                part => writes_of_part[part].push(write),
            }
        }
    }

    let carried_name = |part: usize| ident(&format!("from_part_{part}"));
    let bodies: Vec<Vec<TokenStream>> = (0..parts)
        .map(|part| {
            let mut body = Vec::new();
            // Read the earlier parts' values this part uses.
            let mut loaded = std::collections::BTreeSet::new();
            for &i in operations.iter().filter(|&&i| part_of[i] == part) {
                for a in nodes[i].operands() {
                    let a = a as usize;
                    if is_operation(&nodes[a]) && part_of[a] < part && loaded.insert(a) {
                        let (var, from) = (ident(&format!("x{a}")), carried_name(part_of[a]));
                        let index = Literal::usize_unsuffixed(carried_index[a]);
                        body.push(quote!(let #var: #t = #from[#index];));
                    }
                }
            }
            for &i in operations.iter().filter(|&&i| part_of[i] == part) {
                if second_of_pair[i] {
                    continue;
                }
                if let Some(&(s, c)) = sincos_pair.get(&i) {
                    let (vs, vc) = (ident(&format!("x{s}")), ident(&format!("x{c}")));
                    let Node::Sin(angle) = nodes[s] else {
                        unreachable!("sin node")
                    };
                    let call = p.sincos(operand(f, angle, p));
                    body.push(quote!(let (#vs, #vc): (#t, #t) = #call;));
                    continue;
                }
                let var = ident(&format!("x{i}"));
                let expr = expression(f, nodes[i], p);
                body.push(quote!(let #var: #t = #expr;));
            }
            body.extend(writes_of_part[part].iter().cloned());
            if !carried[part].is_empty() {
                let values = carried[part].iter().map(|&i| ident(&format!("x{i}")));
                body.push(quote!([#(#values),*]));
            }
            body
        })
        .collect();

    let name = ident(&f.name);
    let counts = f.op_counts();
    let doc = format!(
        "{}\n\nGenerated straight-line code: {} operations ({} add/sub, {} mul, {} div, {} neg, {} sin/cos, {} sqrt).",
        f.doc, counts.total(), counts.add, counts.mul, counts.div, counts.neg, counts.trig, counts.sqrt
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
    let part_names: Vec<Ident> = (0..parts)
        .map(|k| ident(&format!("{}_part_{k}", f.name)))
        .collect();
    let part_items = (0..parts).map(|k| {
        let part = &part_names[k];
        let body = &bodies[k];
        let len = Literal::usize_unsuffixed(carried[k].len());
        let inputs = (0..k).map(|j| {
            let (from, len) = (carried_name(j), Literal::usize_unsuffixed(carried[j].len()));
            quote!(#from: &[#t; #len])
        });
        let returns = (!carried[k].is_empty()).then(|| quote!(-> [#t; #len]));
        quote! {
            #[inline(never)]
            #[allow(unused_variables)]
            fn #part(#(#args),*, #(#inputs),*) #returns {
                #(#body)*
            }
        }
    });
    let calls = (0..parts).map(|k| {
        let (part, result) = (&part_names[k], carried_name(k));
        let earlier = (0..k).map(|j| {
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

/// `NV` / `NQ` where the size is one of them, else the number.
fn size_tokens(n: usize, f: &Function) -> TokenStream {
    for (_, len, size) in &f.inputs {
        if *len == n {
            let size = ident(size);
            return quote!(crate::#size);
        }
    }
    let n = Literal::usize_unsuffixed(n);
    quote!(#n)
}

/// A whole source file holding one function, formatted by prettyplease.
pub fn function_file(f: &Function, p: Precision) -> String {
    let item = function_item(f, p);
    let file = quote! {
        //! Generated by `cargo xtask codegen`; do not edit.
        #item
    };
    let parsed: syn::File = syn::parse2(file).expect("the emitter produces valid Rust");
    prettyplease::unparse(&parsed)
}
