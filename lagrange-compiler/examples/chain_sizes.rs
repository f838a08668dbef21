//! Expands `robot!` on a generated serial chain and prints where its expansion's size goes, item by item and
//! function by function (tokens and text bytes): `chain_sizes <links | file.urdf> [derivatives]` (a number of
//! links generates the chain `scripts/long-chains.sh` writes).

use std::time::Instant;

use proc_macro2::{TokenStream, TokenTree};

/// The number of token trees in `tokens`, groups counted with their contents.
fn count(tokens: TokenStream) -> usize {
    tokens.into_iter().map(|t| if let TokenTree::Group(g) = t { 1 + count(g.stream()) } else { 1 }).sum()
}

/// A URDF of `n` revolute links, axes x, y, z in turn, as `scripts/long-chains.sh` writes it.
fn chain(n: usize) -> String {
    let mut s = format!("<?xml version=\"1.0\"?>\n<robot name=\"chain{n}\"><link name=\"l0\"/>\n");
    for i in 1..=n {
        let axis = ["1 0 0", "0 1 0", "0 0 1"][i % 3];
        s += &format!(
            "<link name=\"l{i}\"><inertial><origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/><mass value=\"0.5\"/><inertia \
             ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.0005\"/></inertial></link>\n<joint \
             name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/><origin xyz=\"0 0 0.1\" \
             rpy=\"0 0 0\"/><axis xyz=\"{axis}\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" \
             velocity=\"5\"/></joint>\n",
            i - 1
        );
    }
    s + "</robot>\n"
}

fn main() {
    let mut args = std::env::args().skip(1);
    let what = args.next().unwrap_or_else(|| "20".to_owned());
    let derivatives = args.next().is_some_and(|a| a == "derivatives");
    let dir = std::env::temp_dir().join(format!("chain-sizes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let path = match what.parse::<usize>() {
        Ok(n) => {
            let path = dir.join(format!("chain{n}.urdf"));
            std::fs::write(&path, chain(n)).expect("the URDF is written");
            path
        }
        Err(_) => std::path::absolute(&what).expect("a path"),
    };
    let input: TokenStream = format!("pub struct Chain {{ urdf: {:?}, derivatives: {derivatives} }}", path.display())
        .parse()
        .expect("tokens");
    let start = Instant::now();
    let output = lagrange_compiler::robot_with(input, &lagrange_compiler::Options::default());
    let seconds = start.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&dir);
    let total = count(output.clone());
    let text = output.to_string().len();
    println!("{what}: expansion {seconds:.2} s, {total} tokens, {text} bytes of text");
    let file: syn::File = syn::parse2(output).expect("the expansion parses");
    let mut rows: Vec<(String, usize, usize)> = Vec::new();
    for item in &file.items {
        match item {
            syn::Item::Impl(imp) => {
                let header = {
                    let trait_ = imp.trait_.as_ref().map(|(p, _)| quote::quote!(#p).to_string());
                    trait_.unwrap_or_else(|| "inherent".to_owned())
                };
                for it in &imp.items {
                    let tokens = quote::quote!(#it);
                    let name = match it {
                        syn::ImplItem::Fn(f) => f.sig.ident.to_string(),
                        syn::ImplItem::Const(c) => c.ident.to_string(),
                        _ => "other".to_owned(),
                    };
                    rows.push((format!("{header}::{name}"), count(tokens.clone()), tokens.to_string().len()));
                }
            }
            other => {
                let tokens = quote::quote!(#other);
                rows.push(("(item)".to_owned(), count(tokens.clone()), tokens.to_string().len()));
            }
        }
    }
    rows.sort_by_key(|r| std::cmp::Reverse(r.1));
    println!("{:<60} {:>10} {:>6} {:>12}", "item", "tokens", "%", "bytes");
    for (name, tokens, bytes) in rows.iter().take(30) {
        let share = 100.0 * *tokens as f64 / total as f64;
        println!("{name:<60} {tokens:>10} {share:>6.1} {bytes:>12}");
    }
}
