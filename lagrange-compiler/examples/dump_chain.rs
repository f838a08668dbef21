//! Prints one generated function of a planar chain, formatted: `dump_chain <links> <function>`.

fn main() {
    let mut args = std::env::args().skip(1);
    let n: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(3);
    let function = args.next().unwrap_or_else(|| "mass_matrix".to_owned());
    let name = quote::format_ident!("Chain{}", n);
    let report = lagrange_compiler::report(lagrange_compiler::chain_declaration(&name, n)).expect("derives");
    let file: syn::File = syn::parse2(report.tokens).expect("valid Rust");
    for item in &file.items {
        if let syn::Item::Impl(imp) = item {
            for it in &imp.items {
                if let syn::ImplItem::Fn(f) = it
                    && f.sig.ident == function
                {
                    let (sig, block) = (&f.sig, &f.block);
                    let file: syn::File = syn::parse_quote!(#sig #block);
                    println!("{}", prettyplease::unparse(&file));
                }
            }
        }
    }
}
