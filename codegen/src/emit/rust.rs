//! A [`Function`] as straight-line Rust: one `let` per live operation, no loops, no heap, no
//! panics (constant indices into fixed-size arrays), `libm` for `sin`, `cos`, `sqrt`.

use crate::symbolic::{Function, Node, NodeId};
use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;

/// The floating-point type of an emitted module.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precision {
    /// `f64`, `libm::{sin, cos, sqrt}`.
    F64,
    /// `f32`, `libm::{sinf, cosf, sqrtf}`; constants rounded to the nearest `f32`.
    F32,
}

impl Precision {
    /// `f64` or `f32`.
    pub fn type_name(&self) -> &'static str {
        match self {
            Precision::F64 => "f64",
            Precision::F32 => "f32",
        }
    }
    fn literal(&self, x: f64) -> TokenStream {
        let lit = match self {
            Precision::F64 => Literal::f64_suffixed(x.abs()),
            Precision::F32 => Literal::f32_suffixed((x as f32).abs()),
        };
        if x.is_sign_negative() {
            quote!((-#lit))
        } else {
            quote!(#lit)
        }
    }
    fn libm(&self, f: &str) -> TokenStream {
        let name = match self {
            Precision::F64 => ident(f),
            Precision::F32 => ident(&format!("{f}f")),
        };
        quote!(libm::#name)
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
/// `#[inline(never)]` parts that pass the values crossing a boundary through a small work array
/// (slots reused once a value is dead). Measured: rustc's stack overflows on ~10 000-statement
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
            let func = p.libm(match node {
                Node::Sin(_) => "sin",
                Node::Cos(_) => "cos",
                _ => "sqrt",
            });
            let a = o(a);
            quote!(#func(#a))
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
    let t = ident(p.type_name());
    let live = f.live();
    let nodes = f.graph.nodes();
    let operations: Vec<usize> = (0..nodes.len())
        .filter(|&i| live[i] && is_operation(&nodes[i]))
        .collect();
    let parts = operations.len().div_ceil(MAX_OPERATIONS_PER_PART).max(1);
    let part_size = operations.len().div_ceil(parts).max(1);
    let mut part_of = vec![usize::MAX; nodes.len()];
    for (k, &i) in operations.iter().enumerate() {
        part_of[i] = k / part_size;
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
    // Work-array slots, reused once a value's last reader has loaded it.
    let mut slot = vec![usize::MAX; nodes.len()];
    let mut free: Vec<usize> = Vec::new();
    let mut slots = 0;
    for part in 0..parts {
        for &i in &operations {
            if last_use[i] == part {
                free.push(slot[i]);
            }
        }
        free.sort_unstable_by(|a, b| b.cmp(a));
        for &i in &operations {
            if part_of[i] == part && last_use[i] != usize::MAX {
                slot[i] = free.pop().unwrap_or_else(|| {
                    slots += 1;
                    slots - 1
                });
            }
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

    let bodies: Vec<Vec<TokenStream>> = (0..parts)
        .map(|part| {
            let mut body = Vec::new();
            if parts > 1 {
                // Load the earlier parts' values this part reads.
                let mut loaded = std::collections::BTreeSet::new();
                for &i in operations.iter().filter(|&&i| part_of[i] == part) {
                    for a in nodes[i].operands() {
                        let a = a as usize;
                        if is_operation(&nodes[a]) && part_of[a] < part && loaded.insert(a) {
                            let (var, s) =
                                (ident(&format!("x{a}")), Literal::usize_unsuffixed(slot[a]));
                            body.push(quote!(let #var: #t = w[#s];));
                        }
                    }
                }
            }
            for &i in operations.iter().filter(|&&i| part_of[i] == part) {
                let var = ident(&format!("x{i}"));
                let expr = expression(f, nodes[i], p);
                body.push(quote!(let #var: #t = #expr;));
            }
            for &i in operations
                .iter()
                .filter(|&&i| part_of[i] == part && last_use[i] != usize::MAX)
            {
                let (var, s) = (ident(&format!("x{i}")), Literal::usize_unsuffixed(slot[i]));
                body.push(quote!(w[#s] = #var;));
            }
            body.extend(writes_of_part[part].iter().cloned());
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
    let slots = Literal::usize_unsuffixed(slots.max(1));
    let zero = p.literal(0.0);
    let part_names: Vec<Ident> = (0..parts)
        .map(|k| ident(&format!("{}_part_{k}", f.name)))
        .collect();
    let part_items = part_names.iter().zip(&bodies).map(|(part, body)| {
        quote! {
            #[inline(never)]
            #[allow(unused_variables)]
            fn #part(#(#args),*, w: &mut [#t; #slots]) {
                #(#body)*
            }
        }
    });
    let calls = part_names
        .iter()
        .map(|part| quote!(#part(#(#arg_names),*, &mut w);));
    quote! {
        #(#[doc = #doc_lines])*
        pub fn #name(#(#args),*) {
            let mut w = [#zero; #slots];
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
