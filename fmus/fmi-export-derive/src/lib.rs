//! `#[derive(FmuVariables)]`: an FMU's variables declared once, on the fields of its struct.
//!
//! Re-exported as `fmi_export::FmuVariables`; see the `fmi-export` crate documentation for the
//! attribute reference. The derive generates
//!
//! * `impl fmi_export::FmuVariables` (identifier, description, default experiment and the
//!   `Var` table in value-reference order),
//! * `impl Default` from the `start` values (fields without `start` take `Default::default()`),
//! * a module (`vr` unless renamed) with one `u32` constant per variable, named after the
//!   variable in upper case.
//!
//! Everything that can be checked without running the model is checked here and reported as a
//! compile error on the offending token: unknown units and declared types (against
//! `model_description::units`), `depends_on` names that are no variable, duplicate or missing
//! value references, unsupported field types, and options that do not fit the field.

use model_description::units;
use proc_macro::TokenStream;
use proc_macro2::{Span, TokenStream as TokenStream2};
use quote::{format_ident, quote};
use std::collections::{BTreeMap, HashMap};
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::spanned::Spanned;
use syn::{bracketed, Attribute, Data, DeriveInput, Error, Expr, Fields, Ident, LitInt, LitStr, Result, Token, Type};

#[proc_macro_derive(FmuVariables, attributes(fmu, var))]
pub fn derive_fmu_variables(input: TokenStream) -> TokenStream {
    let input = syn::parse_macro_input!(input as DeriveInput);
    match expand(input) {
        Ok(ts) => ts.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

/// `#[derive(FmuEnum)]` on a fieldless enum with explicit `i32` discriminants: the Rust side of an
/// FMI Integer variable that selects a mode (`#[var(.., enumeration = TheEnum)]`).
#[proc_macro_derive(FmuEnum)]
pub fn derive_fmu_enum(input: TokenStream) -> TokenStream {
    let input = syn::parse_macro_input!(input as DeriveInput);
    match expand_enum(input) {
        Ok(ts) => ts.into(),
        Err(e) => e.to_compile_error().into(),
    }
}

fn expand_enum(input: DeriveInput) -> Result<TokenStream2> {
    let name = &input.ident;
    let Data::Enum(data) = &input.data else {
        return Err(Error::new(input.span(), "`FmuEnum` can only be derived for an enum"));
    };
    let mut items = Vec::new();
    for v in &data.variants {
        if !matches!(v.fields, Fields::Unit) {
            return Err(Error::new(v.span(), "an `FmuEnum` variant has no fields"));
        }
        let Some((_, disc)) = &v.discriminant else {
            return Err(Error::new(
                v.span(),
                "an `FmuEnum` variant needs an explicit value (`Variant = 0`): it is the FMI Integer",
            ));
        };
        let value: i64 = match disc {
            Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(n), .. }) => n.base10_parse()?,
            Expr::Unary(syn::ExprUnary { op: syn::UnOp::Neg(_), expr, .. }) => match &**expr {
                Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(n), .. }) => -n.base10_parse::<i64>()?,
                _ => return Err(Error::new(disc.span(), "expected an integer literal")),
            },
            _ => return Err(Error::new(disc.span(), "expected an integer literal")),
        };
        let value = i32::try_from(value).map_err(|_| Error::new(disc.span(), "the value must fit an i32"))?;
        items.push((v.ident.clone(), value));
    }
    if items.is_empty() {
        return Err(Error::new(input.span(), "an `FmuEnum` needs at least one variant"));
    }
    let min = items.iter().map(|i| i.1).min().expect("non-empty");
    let max = items.iter().map(|i| i.1).max().expect("non-empty");
    let names: Vec<String> = items.iter().map(|i| i.0.to_string()).collect();
    let values: Vec<i32> = items.iter().map(|i| i.1).collect();
    let idents: Vec<&Ident> = items.iter().map(|i| &i.0).collect();
    let valid = items.iter().map(|(n, v)| format!("{v} ({n})")).collect::<Vec<_>>().join(", ");
    Ok(quote! {
        impl ::fmi_export::FmuEnum for #name {
            const ITEMS: &'static [(&'static str, i32)] = &[#((#names, #values)),*];
            const MIN: i32 = #min;
            const MAX: i32 = #max;
        }
        impl ::core::convert::TryFrom<i32> for #name {
            type Error = ::std::string::String;
            fn try_from(v: i32) -> ::core::result::Result<Self, Self::Error> {
                match v {
                    #(#values => Ok(#name::#idents),)*
                    k => Err(::std::format!("{} is not one of {}", k, #valid)),
                }
            }
        }
        impl ::core::convert::From<#name> for i32 {
            fn from(e: #name) -> i32 {
                e as i32
            }
        }
    })
}

// ------------------------------------------------------------------------------------------------
// Struct-level attribute
// ------------------------------------------------------------------------------------------------

#[derive(Default)]
struct FmuAttr {
    identifier: Option<LitStr>,
    description: Option<LitStr>,
    /// start, stop, step, tolerance
    experiment: Option<[Option<Expr>; 4]>,
    /// `let name = expr;` run before the start values are evaluated.
    bindings: Vec<(Ident, Expr)>,
    vr_module: Option<Ident>,
    /// Named lists of fields usable in `depends_on`.
    dependency_sets: Vec<(Ident, Vec<Ident>)>,
    /// `params = T`: the physics parameter struct that `maps_to` fields are spelled against.
    params: Option<Type>,
}

fn parse_ident_list(input: ParseStream) -> Result<Vec<Ident>> {
    let content;
    bracketed!(content in input);
    let list = Punctuated::<Ident, Token![,]>::parse_terminated(&content)?;
    Ok(list.into_iter().collect())
}

fn parse_fmu_attr(attrs: &[Attribute]) -> Result<FmuAttr> {
    let mut out = FmuAttr::default();
    for attr in attrs.iter().filter(|a| a.path().is_ident("fmu")) {
        attr.parse_nested_meta(|meta| {
            let key = meta.path.get_ident().map(|i| i.to_string()).unwrap_or_default();
            match key.as_str() {
                "identifier" => out.identifier = Some(meta.value()?.parse()?),
                "description" => out.description = Some(meta.value()?.parse()?),
                "vr_module" => out.vr_module = Some(meta.value()?.parse()?),
                "params" => out.params = Some(meta.value()?.parse()?),
                "default_experiment" => {
                    let mut exp: [Option<Expr>; 4] = Default::default();
                    meta.parse_nested_meta(|m| {
                        let k = m.path.get_ident().map(|i| i.to_string()).unwrap_or_default();
                        let slot = match k.as_str() {
                            "start" => 0,
                            "stop" => 1,
                            "step" => 2,
                            "tolerance" => 3,
                            _ => return Err(m.error("expected `start`, `stop`, `step` or `tolerance`")),
                        };
                        exp[slot] = Some(m.value()?.parse()?);
                        Ok(())
                    })?;
                    out.experiment = Some(exp);
                }
                "start_bindings" => {
                    meta.parse_nested_meta(|m| {
                        let name = m.path.require_ident()?.clone();
                        out.bindings.push((name, m.value()?.parse()?));
                        Ok(())
                    })?;
                }
                "dependency_set" => {
                    meta.parse_nested_meta(|m| {
                        let name = m.path.require_ident()?.clone();
                        let list = parse_ident_list(m.value()?)?;
                        out.dependency_sets.push((name, list));
                        Ok(())
                    })?;
                }
                _ => {
                    return Err(meta.error(
                        "unknown `fmu` option; expected `identifier`, `description`, `default_experiment(..)`, \
                         `start_bindings(..)`, `dependency_set(..)`, `params` or `vr_module`",
                    ))
                }
            }
            Ok(())
        })?;
    }
    Ok(out)
}

// ------------------------------------------------------------------------------------------------
// Field-level attribute
// ------------------------------------------------------------------------------------------------

#[derive(Clone, Copy, PartialEq)]
enum Role {
    Parameter,
    Tunable,
    Input,
    Output,
    CalculatedParameter,
    Local,
    Constant,
}

enum DeclaredType {
    Unit(LitStr),
    Type(Ident),
}

/// One element of `depends_on = [...]`: a field or a dependency set.
struct DependsOn {
    items: Vec<Ident>,
}

impl Parse for DependsOn {
    fn parse(input: ParseStream) -> Result<Self> {
        if input.peek(syn::token::Bracket) {
            Ok(DependsOn { items: parse_ident_list(input)? })
        } else {
            Ok(DependsOn { items: vec![input.parse()?] })
        }
    }
}

#[derive(Default)]
struct VarAttr {
    span: Option<Span>,
    role: Option<(Role, Span)>,
    skip: bool,
    discrete: bool,
    initial: Option<Ident>,
    declared: Option<DeclaredType>,
    min: Option<Expr>,
    max: Option<Expr>,
    start: Option<Expr>,
    default: Option<Expr>,
    depends_on: Option<DependsOn>,
    vr: Option<LitInt>,
    name: Option<LitStr>,
    enumeration: Option<syn::Path>,
    component_descriptions: Option<Vec<LitStr>>,
    /// `maps_to = a.b` or `maps_to = [a.b, c.d]`: fields of the `params` struct this variable sets.
    maps_to: Vec<Expr>,
}

fn parse_var_attr(attrs: &[Attribute]) -> Result<Option<VarAttr>> {
    let mut found = None::<VarAttr>;
    for attr in attrs.iter().filter(|a| a.path().is_ident("var")) {
        let out = found.get_or_insert_with(VarAttr::default);
        out.span = Some(attr.span());
        attr.parse_nested_meta(|meta| {
            let ident = meta.path.require_ident()?;
            let key = ident.to_string();
            let role = match key.as_str() {
                "parameter" => Some(Role::Parameter),
                "tunable" => Some(Role::Tunable),
                "input" => Some(Role::Input),
                "output" => Some(Role::Output),
                "calculated_parameter" => Some(Role::CalculatedParameter),
                "local" => Some(Role::Local),
                "constant" => Some(Role::Constant),
                _ => None,
            };
            if let Some(r) = role {
                if out.role.is_some() {
                    return Err(meta.error("a variable has one causality"));
                }
                out.role = Some((r, ident.span()));
                return Ok(());
            }
            match key.as_str() {
                "skip" => out.skip = true,
                "discrete" => out.discrete = true,
                "initial" => {
                    let i: Ident = meta.value()?.parse()?;
                    if !["exact", "approx", "calculated"].contains(&i.to_string().as_str()) {
                        return Err(Error::new(i.span(), "`initial` is one of `exact`, `approx`, `calculated`"));
                    }
                    out.initial = Some(i);
                }
                "unit" => {
                    if out.declared.is_some() {
                        return Err(meta.error("give either `unit` or `ty`, not both"));
                    }
                    out.declared = Some(DeclaredType::Unit(meta.value()?.parse()?));
                }
                "ty" => {
                    if out.declared.is_some() {
                        return Err(meta.error("give either `unit` or `ty`, not both"));
                    }
                    let v = meta.value()?;
                    let id = if v.peek(LitStr) {
                        let s: LitStr = v.parse()?;
                        Ident::new(&s.value(), s.span())
                    } else {
                        v.parse()?
                    };
                    out.declared = Some(DeclaredType::Type(id));
                }
                "range" => {
                    let e: Expr = meta.value()?.parse()?;
                    match e {
                        Expr::Range(r) if matches!(r.limits, syn::RangeLimits::Closed(_)) => {
                            let (Some(lo), Some(hi)) = (r.start, r.end) else {
                                return Err(meta.error("`range = min..=max` needs both bounds (or use `min =` / `max =`)"));
                            };
                            out.min = Some(*lo);
                            out.max = Some(*hi);
                        }
                        other => return Err(Error::new(other.span(), "expected an inclusive range `min..=max`")),
                    }
                }
                "min" => out.min = Some(meta.value()?.parse()?),
                "max" => out.max = Some(meta.value()?.parse()?),
                "start" => out.start = Some(meta.value()?.parse()?),
                "default" => out.default = Some(meta.value()?.parse()?),
                "depends_on" => out.depends_on = Some(meta.value()?.parse()?),
                "vr" => out.vr = Some(meta.value()?.parse()?),
                "name" => out.name = Some(meta.value()?.parse()?),
                "enumeration" => out.enumeration = Some(meta.value()?.parse()?),
                "maps_to" => {
                    let e: Expr = meta.value()?.parse()?;
                    let paths: Vec<Expr> = match e {
                        Expr::Array(a) => a.elems.into_iter().collect(),
                        e => vec![e],
                    };
                    for p in &paths {
                        if !is_field_path(p) {
                            return Err(Error::new(p.span(), "`maps_to` takes a field path such as `wheel.motor.resistance`"));
                        }
                    }
                    if paths.is_empty() {
                        return Err(meta.error("`maps_to` needs at least one field path"));
                    }
                    out.maps_to = paths;
                }
                "components" => {
                    let v = meta.value()?;
                    let content;
                    bracketed!(content in v);
                    let list = Punctuated::<LitStr, Token![,]>::parse_terminated(&content)?;
                    out.component_descriptions = Some(list.into_iter().collect());
                }
                _ => {
                    return Err(meta.error(
                        "unknown `var` option; expected a causality (`parameter`, `tunable`, `input`, `output`, \
                         `calculated_parameter`, `local`, `constant`), `skip`, `discrete`, `initial`, `unit`, `ty`, \
                         `range`, `min`, `max`, `start`, `default`, `depends_on`, `vr`, `name`, `enumeration`, `components` or `maps_to`",
                    ))
                }
            }
            Ok(())
        })?;
    }
    Ok(found)
}

/// `a`, `a.b`, `a.b.c`, …: a path of named fields.
fn is_field_path(e: &Expr) -> bool {
    match e {
        Expr::Path(p) => p.qself.is_none() && p.path.get_ident().is_some(),
        Expr::Field(f) => matches!(f.member, syn::Member::Named(_)) && is_field_path(&f.base),
        _ => false,
    }
}

/// The binding that holds `T::default()` for the `start` of `maps_to` fields.
const PARAMS_BINDING: &str = "__fmu_params";

fn doc_comment(attrs: &[Attribute]) -> String {
    let mut lines = Vec::new();
    for a in attrs.iter().filter(|a| a.path().is_ident("doc")) {
        if let syn::Meta::NameValue(nv) = &a.meta {
            if let Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) = &nv.value {
                let line = s.value().trim().to_string();
                if !line.is_empty() {
                    lines.push(line);
                }
            }
        }
    }
    lines.join(" ")
}

// ------------------------------------------------------------------------------------------------
// Field types
// ------------------------------------------------------------------------------------------------

#[derive(Clone, Copy, PartialEq)]
enum Scalar {
    Real,
    Integer,
    Boolean,
    String,
}

enum FieldKind {
    Scalar(Scalar),
    /// `[f64; 3]`, exposed as `<name>_x`, `_y`, `_z`.
    Vector3,
}

fn field_kind(ty: &Type) -> Result<FieldKind> {
    let unsupported = || {
        Error::new(
            ty.span(),
            "unsupported type for an FMI variable: expected `f64` (Real), `i32` (Integer), `bool` (Boolean), \
             `String` (String) or `[f64; 3]` (three Reals `_x`, `_y`, `_z`); a field without `#[var]` is internal state",
        )
    };
    match ty {
        Type::Path(p) if p.qself.is_none() => {
            let last = p.path.segments.last().ok_or_else(unsupported)?;
            if !last.arguments.is_none() {
                return Err(unsupported());
            }
            Ok(FieldKind::Scalar(match last.ident.to_string().as_str() {
                "f64" => Scalar::Real,
                "i32" => Scalar::Integer,
                "bool" => Scalar::Boolean,
                "String" => Scalar::String,
                _ => return Err(unsupported()),
            }))
        }
        Type::Array(a) => {
            let elem_ok = matches!(&*a.elem, Type::Path(p) if p.path.is_ident("f64"));
            let len_ok =
                matches!(&a.len, Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(n), .. }) if n.base10_digits() == "3");
            if elem_ok && len_ok {
                Ok(FieldKind::Vector3)
            } else {
                Err(unsupported())
            }
        }
        _ => Err(unsupported()),
    }
}

// ------------------------------------------------------------------------------------------------
// Expansion
// ------------------------------------------------------------------------------------------------

/// One scalar variable after flattening.
struct Scalarvar {
    name: String,
    name_span: Span,
    access: TokenStream2,
    scalar: Scalar,
    description: String,
    field_index: usize,
    vr: Option<(u32, Span)>,
}

struct VarField {
    ident: Ident,
    attr: VarAttr,
    kind: FieldKind,
    /// Indices into the list of scalar variables.
    scalars: Vec<usize>,
}

fn expand(input: DeriveInput) -> Result<TokenStream2> {
    let name = &input.ident;
    if !input.generics.params.is_empty() {
        return Err(Error::new(input.generics.span(), "`FmuVariables` needs a struct without generic parameters"));
    }
    let fields = match &input.data {
        Data::Struct(s) => match &s.fields {
            Fields::Named(f) => &f.named,
            _ => return Err(Error::new(input.span(), "`FmuVariables` needs a struct with named fields")),
        },
        _ => return Err(Error::new(input.span(), "`FmuVariables` can only be derived for a struct")),
    };
    let fmu = parse_fmu_attr(&input.attrs)?;

    let Collected { scalars, var_fields, default_inits } = collect_variables(fields, &fmu)?;
    check_unique_names(&scalars)?;
    let vrs = assign_value_references(&scalars)?;
    let (field_names, sets) = dependency_sets(&fmu, &var_fields, &scalars)?;
    let var_exprs = var_table(&var_fields, &scalars, &vrs, &field_names, &sets)?;
    let identifier = fmu.identifier.as_ref().map(|l| l.value()).unwrap_or_else(|| name.to_string());
    let description = fmu.description.as_ref().map(|l| l.value()).unwrap_or_default();
    let experiment = default_experiment_fn(&fmu);
    let vr_module = vr_module(&fmu, &scalars, &vrs, &identifier)?;

    let params_binding = format_ident!("{}", PARAMS_BINDING);
    let params_default = fmu.params.as_ref().map(|t| {
        quote! { let #params_binding: #t = ::core::default::Default::default(); }
    });
    let bindings = fmu.bindings.iter().map(|(id, e)| quote! { let #id = #e; });
    let params_adapter = params_adapter(name, fmu.params.as_ref(), &var_fields);

    Ok(quote! {
        impl ::fmi_export::FmuVariables for #name {
            const MODEL_IDENTIFIER: &'static str = #identifier;
            const DESCRIPTION: &'static str = #description;
            // bounds are often rounded on purpose (e.g. 3.1416 as an upper limit near pi)
            #[allow(clippy::approx_constant)]
            fn variables() -> ::std::vec::Vec<::fmi_export::Var<Self>> {
                ::std::vec![ #(#var_exprs),* ]
            }
            #experiment
        }

        impl ::core::default::Default for #name {
            #[allow(clippy::redundant_field_names)]
            #[allow(unused_variables)]
            fn default() -> Self {
                #params_default
                #(#bindings)*
                #name { #(#default_inits),* }
            }
        }

        #params_adapter

        #vr_module
    })
}
/// The variables of the struct's fields, flattened to scalars, and the `Default` initialisers.
struct Collected {
    scalars: Vec<Scalarvar>,
    var_fields: Vec<VarField>,
    default_inits: Vec<TokenStream2>,
}

/// Parses every field's `#[var]` and checks what fits the field alone.
fn collect_variables(fields: &Punctuated<syn::Field, Token![,]>, fmu: &FmuAttr) -> Result<Collected> {
    let mut scalars: Vec<Scalarvar> = Vec::new();
    let mut var_fields: Vec<VarField> = Vec::new();
    let mut default_inits = Vec::new();
    for field in fields {
        let ident = field.ident.clone().expect("named field");
        let attr = parse_var_attr(&field.attrs)?;
        let attr = match attr {
            None => {
                default_inits.push(quote! { #ident: ::core::default::Default::default() });
                continue;
            }
            Some(a) if a.skip => {
                if a.role.is_some() || a.start.is_some() || a.declared.is_some() || a.vr.is_some() {
                    return Err(Error::new(
                        a.span.unwrap_or_else(|| ident.span()),
                        "a `skip` field is internal state: it only takes `default = expr`",
                    ));
                }
                let init = match &a.default {
                    Some(e) => quote! { #e },
                    None => quote! { ::core::default::Default::default() },
                };
                default_inits.push(quote! { #ident: #init });
                continue;
            }
            Some(a) => a,
        };
        if attr.default.is_some() {
            return Err(Error::new(
                attr.span.unwrap_or_else(|| ident.span()),
                "`default = ..` is for `skip` fields; a variable takes `start = ..`",
            ));
        }
        if attr.role.is_none() {
            return Err(Error::new(
                attr.span.unwrap_or_else(|| ident.span()),
                "a variable needs a causality: `parameter`, `tunable`, `input`, `output`, `calculated_parameter`, \
                 `local` or `constant` (or `skip` for internal state)",
            ));
        }
        let kind = field_kind(&field.ty)?;
        if let Some(e) = &attr.enumeration {
            if !matches!(kind, FieldKind::Scalar(Scalar::Integer)) {
                return Err(Error::new(e.span(), "`enumeration` is for `i32` fields (FMI Integer)"));
            }
            if attr.min.is_some() || attr.max.is_some() {
                return Err(Error::new(
                    e.span(),
                    "an enumeration's range is that of its variants: drop `range`/`min`/`max`",
                ));
            }
        }
        if let Some(first) = attr.maps_to.first() {
            if fmu.params.is_none() {
                return Err(Error::new(first.span(), "`maps_to` needs `#[fmu(params = TheParamsStruct)]`"));
            }
            if attr.start.is_some() {
                return Err(Error::new(
                    first.span(),
                    "a `maps_to` variable takes its start from the params' default: drop `start`",
                ));
            }
            if attr.enumeration.is_some() || !matches!(kind, FieldKind::Scalar(_)) {
                return Err(Error::new(first.span(), "`maps_to` is for scalar variables without `enumeration`"));
            }
        }
        let params_binding = format_ident!("{}", PARAMS_BINDING);
        let init = match (&attr.start, &attr.enumeration, attr.maps_to.first()) {
            (Some(e), Some(_), _) => quote! { ::core::convert::Into::<i32>::into(#e) },
            (Some(e), None, _) => quote! { #e },
            (None, _, Some(path)) => quote! { #params_binding.#path },
            (None, _, None) => quote! { ::core::default::Default::default() },
        };
        default_inits.push(quote! { #ident: #init });

        let base_name = attr.name.as_ref().map(|s| s.value()).unwrap_or_else(|| ident.to_string());
        let name_span = attr.name.as_ref().map(|s| s.span()).unwrap_or_else(|| ident.span());
        let description = doc_comment(&field.attrs);
        let vr = match &attr.vr {
            Some(l) => Some((l.base10_parse::<u32>()?, l.span())),
            None => None,
        };
        let field_index = var_fields.len();
        let mut idx = Vec::new();
        match kind {
            FieldKind::Scalar(s) => {
                if attr.component_descriptions.is_some() {
                    return Err(Error::new(ident.span(), "`components` is for `[f64; 3]` fields"));
                }
                idx.push(scalars.len());
                scalars.push(Scalarvar {
                    name: base_name,
                    name_span,
                    access: quote! { m.#ident },
                    scalar: s,
                    description,
                    field_index,
                    vr,
                });
            }
            FieldKind::Vector3 => {
                if let Some(c) = &attr.component_descriptions {
                    if c.len() != 3 {
                        return Err(Error::new(ident.span(), "`components` needs three descriptions (x, y, z)"));
                    }
                }
                for (k, suffix) in ["x", "y", "z"].iter().enumerate() {
                    let desc = match &attr.component_descriptions {
                        Some(c) => c[k].value(),
                        None if description.is_empty() => String::new(),
                        None => format!("{description}, {suffix}"),
                    };
                    let k_lit = syn::Index::from(k);
                    idx.push(scalars.len());
                    scalars.push(Scalarvar {
                        name: format!("{base_name}_{suffix}"),
                        name_span,
                        access: quote! { m.#ident[#k_lit] },
                        scalar: Scalar::Real,
                        description: desc,
                        field_index,
                        // an explicit vr pins the x component; y and z follow it
                        vr: vr.map(|(n, s)| (n + k as u32, s)),
                    });
                }
            }
        }
        var_fields.push(VarField { ident, attr, kind, scalars: idx });
    }
    Ok(Collected { scalars, var_fields, default_inits })
}

/// Two variables may not share a name.
fn check_unique_names(scalars: &[Scalarvar]) -> Result<()> {
    let mut by_name: HashMap<String, usize> = HashMap::new();
    for (i, s) in scalars.iter().enumerate() {
        if by_name.insert(s.name.clone(), i).is_some() {
            return Err(Error::new(s.name_span, format!("two variables are named `{}`", s.name)));
        }
    }
    Ok(())
}

/// Value references: explicit ones are reserved, the others take the lowest free numbers
/// in declaration order (so a struct without `vr` numbers its variables 0, 1, 2, ...).
fn assign_value_references(scalars: &[Scalarvar]) -> Result<Vec<u32>> {
    let n = scalars.len();
    let mut taken: BTreeMap<u32, usize> = BTreeMap::new();
    for (i, s) in scalars.iter().enumerate() {
        if let Some((v, span)) = s.vr {
            if let Some(&other) = taken.get(&v) {
                return Err(Error::new(
                    span,
                    format!("duplicate value reference {v}: already used by `{}`", scalars[other].name),
                ));
            }
            taken.insert(v, i);
        }
    }
    let mut vrs = vec![0u32; n];
    let mut next = 0u32;
    for (i, s) in scalars.iter().enumerate() {
        match s.vr {
            Some((v, _)) => vrs[i] = v,
            None => {
                while taken.contains_key(&next) {
                    next += 1;
                }
                vrs[i] = next;
                taken.insert(next, i);
            }
        }
    }
    // the export layer indexes its table by value reference, so they must be 0..n
    for (i, s) in scalars.iter().enumerate() {
        if vrs[i] as usize >= n {
            let span = s.vr.map(|(_, sp)| sp).unwrap_or(s.name_span);
            return Err(Error::new(
                span,
                format!(
                    "value reference {} of `{}` leaves a gap: the {n} variables must use 0..{} (the export layer indexes by value reference)",
                    vrs[i],
                    s.name,
                    n.saturating_sub(1)
                ),
            ));
        }
    }
    Ok(vrs)
}

/// The field index of every variable field by name, and the `dependency_set`s as variable names.
type DependencyLookup = (HashMap<String, usize>, HashMap<String, Vec<String>>);

fn dependency_sets(fmu: &FmuAttr, var_fields: &[VarField], scalars: &[Scalarvar]) -> Result<DependencyLookup> {
    let field_names: HashMap<String, usize> =
        var_fields.iter().enumerate().map(|(i, f)| (f.ident.to_string(), i)).collect();
    let mut sets: HashMap<String, Vec<String>> = HashMap::new();
    for (set, members) in &fmu.dependency_sets {
        let mut names = Vec::new();
        for m in members {
            let Some(&fi) = field_names.get(&m.to_string()) else {
                return Err(Error::new(m.span(), format!("`dependency_set` `{set}` names no variable field `{m}`")));
            };
            for &si in &var_fields[fi].scalars {
                names.push(scalars[si].name.clone());
            }
        }
        if sets.insert(set.to_string(), names).is_some() {
            return Err(Error::new(set.span(), format!("two dependency sets are named `{set}`")));
        }
    }
    Ok((field_names, sets))
}

/// The `Var` builder expressions, in value-reference order.
fn var_table(
    var_fields: &[VarField],
    scalars: &[Scalarvar],
    vrs: &[u32],
    field_names: &HashMap<String, usize>,
    sets: &HashMap<String, Vec<String>>,
) -> Result<Vec<TokenStream2>> {
    let mut entries: Vec<(u32, TokenStream2)> = Vec::new();
    for f in var_fields {
        let a = &f.attr;
        let (role, role_span) = a.role.expect("checked");
        let deps: Option<Vec<String>> = match &a.depends_on {
            None => None,
            Some(d) => {
                if !matches!(role, Role::Output | Role::CalculatedParameter) {
                    return Err(Error::new(
                        d.items.first().map(|i| i.span()).unwrap_or(role_span),
                        "`depends_on` is for outputs and calculated parameters",
                    ));
                }
                let mut out = Vec::new();
                for item in &d.items {
                    let key = item.to_string();
                    if let Some(fi) = field_names.get(&key) {
                        for &si in &var_fields[*fi].scalars {
                            out.push(scalars[si].name.clone());
                        }
                    } else if let Some(set) = sets.get(&key) {
                        out.extend(set.iter().cloned());
                    } else {
                        return Err(Error::new(
                            item.span(),
                            format!("`depends_on` names no variable field (or dependency set) `{key}`"),
                        ));
                    }
                }
                Some(out)
            }
        };
        let declared = match &a.declared {
            None => quote! {},
            Some(DeclaredType::Unit(u)) => {
                if units::find_unit(&u.value()).is_none() {
                    let known: Vec<_> = units::UNITS.iter().map(|u| u.name).collect();
                    return Err(Error::new(
                        u.span(),
                        format!("unknown unit `{}`; the known units are: {}", u.value(), known.join(", ")),
                    ));
                }
                quote! { .unit(#u) }
            }
            Some(DeclaredType::Type(t)) => {
                let s = t.to_string();
                if units::find_simple_type(&s).is_none() {
                    let known: Vec<_> = units::SIMPLE_TYPES.iter().map(|t| t.name).collect();
                    return Err(Error::new(
                        t.span(),
                        format!("unknown declared type `{s}`; the known types are: {}", known.join(", ")),
                    ));
                }
                quote! { .of_type(#s) }
            }
        };
        let is_real = matches!(f.kind, FieldKind::Vector3 | FieldKind::Scalar(Scalar::Real));
        let is_numeric = is_real || matches!(f.kind, FieldKind::Scalar(Scalar::Integer));
        if a.declared.is_some() && !is_real {
            return Err(Error::new(f.ident.span(), "`unit` and `ty` are for Real (`f64`) variables"));
        }
        if (a.min.is_some() || a.max.is_some()) && !is_numeric {
            return Err(Error::new(f.ident.span(), "`range`, `min` and `max` are for Real and Integer variables"));
        }
        let mut min = a.min.as_ref().map(|e| quote! { .min(<f64 as ::core::convert::From<_>>::from(#e)) });
        let mut max = a.max.as_ref().map(|e| quote! { .max(<f64 as ::core::convert::From<_>>::from(#e)) });
        if let Some(e) = &a.enumeration {
            // an FMI Integer with the range of the variants (an Enumeration type would change the
            // published interface)
            min = Some(quote! { .enumeration::<#e>() });
            max = None;
        }
        let role_call = match role {
            Role::Parameter => quote! { .parameter() },
            Role::Tunable => quote! { .tunable() },
            Role::Input => quote! { .input() },
            Role::Output => quote! { .output() },
            Role::CalculatedParameter => quote! { .calculated_parameter() },
            Role::Local => quote! { .local() },
            Role::Constant => quote! { .local().constant() },
        };
        let discrete = a.discrete.then(|| quote! { .discrete() });
        let initial = a.initial.as_ref().map(|i| {
            let v = match i.to_string().as_str() {
                "exact" => quote! { Exact },
                "approx" => quote! { Approx },
                _ => quote! { Calculated },
            };
            quote! { .initial(::fmi_export::model_description::Initial::#v) }
        });
        let deps = deps.map(|d| quote! { .depends_on(&[#(#d),*]) });
        for &si in &f.scalars {
            let s = &scalars[si];
            let ctor = match s.scalar {
                Scalar::Real => quote! { real },
                Scalar::Integer => quote! { integer },
                Scalar::Boolean => quote! { boolean },
                Scalar::String => quote! { string },
            };
            let vname = &s.name;
            let access = &s.access;
            let desc = &s.description;
            debug_assert_eq!(s.field_index, f.scalars.first().map(|&i| scalars[i].field_index).unwrap_or(0));
            entries.push((
                vrs[si],
                quote! {
                    ::fmi_export::Var::<Self>::#ctor(#vname, |m| &mut #access)
                        #role_call #discrete #initial #declared #min #max
                        .describe(#desc) #deps
                },
            ));
        }
    }
    entries.sort_by_key(|(v, _)| *v);
    Ok(entries.into_iter().map(|(_, e)| e).collect())
}

/// `fn default_experiment()` of `#[fmu(default_experiment(..))]`.
fn default_experiment_fn(fmu: &FmuAttr) -> Option<TokenStream2> {
    fmu.experiment.as_ref().map(|exp| {
        let start = exp[0].as_ref().map(|e| quote! { #e }).unwrap_or_else(|| quote! { 0.0 });
        let stop = exp[1].as_ref().map(|e| quote! { #e }).unwrap_or_else(|| quote! { 10.0 });
        let step = exp[2].as_ref().map(|e| quote! { #e }).unwrap_or_else(|| quote! { 0.01 });
        let tol = exp[3].as_ref().map(|e| quote! { Some(#e) }).unwrap_or_else(|| quote! { None });
        quote! {
            fn default_experiment() -> ::fmi_export::model_description::DefaultExperiment {
                ::fmi_export::model_description::DefaultExperiment {
                    start_time: #start, stop_time: #stop, step_size: #step, tolerance: #tol,
                }
            }
        }
    })
}

/// The module of value-reference constants.
fn vr_module(fmu: &FmuAttr, scalars: &[Scalarvar], vrs: &[u32], identifier: &str) -> Result<TokenStream2> {
    let n = scalars.len();
    let module = fmu.vr_module.clone().unwrap_or_else(|| format_ident!("vr"));
    let mut consts = Vec::new();
    let mut const_names: HashMap<String, String> = HashMap::new();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| vrs[i]);
    for i in order {
        let s = &scalars[i];
        let cname = s.name.to_uppercase();
        if let Some(other) = const_names.insert(cname.clone(), s.name.clone()) {
            return Err(Error::new(
                s.name_span,
                format!("variables `{other}` and `{}` both give the constant `{module}::{cname}`", s.name),
            ));
        }
        let id = Ident::new(&cname, Span::call_site());
        let v = vrs[i];
        let doc = format!("`{}`", s.name);
        consts.push(quote! { #[doc = #doc] pub const #id: u32 = #v; });
    }
    let module_doc = format!("Value references of the variables of `{identifier}`.");
    Ok(quote! {
        #[doc = #module_doc]
        #[allow(dead_code)]
        pub mod #module {
            #(#consts)*
        }
    })
}

/// `impl Model { fn write_params(&self, &mut T); fn mapped_params(&self) -> T }` for
/// `#[fmu(params = T)]`: every `maps_to` field copied into its place(s) in `T`, so that each such
/// parameter is spelled once, on its field.
fn params_adapter(name: &Ident, params: Option<&Type>, fields: &[VarField]) -> TokenStream2 {
    let Some(t) = params else {
        return quote! {};
    };
    let mut writes = Vec::new();
    for f in fields {
        let ident = &f.ident;
        for path in &f.attr.maps_to {
            writes.push(quote! { params.#path = self.#ident; });
        }
    }
    let doc_write = format!(
        "Copies every parameter declared `maps_to` into its field(s) of [`{}`].",
        quote! { #t }.to_string().replace(' ', "")
    );
    let doc_mapped = format!(
        "[`{}`] with the `maps_to` parameters taken from the variables, the rest from its `Default`.",
        quote! { #t }.to_string().replace(' ', "")
    );
    quote! {
        impl #name {
            #[doc = #doc_write]
            pub fn write_params(&self, params: &mut #t) {
                #(#writes)*
            }
            #[doc = #doc_mapped]
            pub fn mapped_params(&self) -> #t {
                let mut params: #t = ::core::default::Default::default();
                self.write_params(&mut params);
                params
            }
        }
    }
}
