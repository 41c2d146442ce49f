//! One declaration per value type: [`py_record!`] generates the whole
//! attribute surface of a frozen pyclass from one list of fields.
//!
//! For each field (its doc comment, Python name, Rust return type, the
//! expression that reads it, and optionally the converter that sets it) the
//! macro emits
//! - the `#[getter]`, with the doc text (so `help()`, the runtime
//!   `__doc__` and the generated `.pyi` stub all show the same words);
//! - its entry in `to_dict()` and, unless the field is declared under
//!   `hidden`, in `__repr__` (Python's `repr` of each value: `None`, `'str'`,
//!   `1e-05`, never Rust's `Some(…)`);
//! - for fields with a converter (`=> convert`), the keyword handling of the
//!   constructor and of `replace(**changes)` ([`Record::set_field`]), and the
//!   `Keyword arguments` section of the class docstring;
//! - the stub registration (`pyo3-stub-gen`), from which
//!   `python/aes/_core.pyi` is generated (`src/bin/stub_gen.rs`).
//!
//! `derived` fields are read-only getters computed from the value; they are
//! neither in `to_dict()` nor in `__repr__`. The methods every value class
//! has alike come from the declaration too: `keywords(...)` makes the
//! keyword constructor and `replace` ([`crate::config::apply_keywords`]),
//! `replace = all_fields` the `replace` of a class with its own
//! constructor, and `value { eq; hash; pickle; }` `__eq__`, `__hash__` and
//! `__getnewargs_ex__`. Methods that are not about the fields (`standard`,
//! `from_toml`, `pose_at`, …) are written out in `methods { … }` and pasted
//! into the same `#[pymethods]` block, before those.
//!
//! Adding a field to a type is one more line in its declaration.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};

/// What the macro generates besides the pymethods, for the shared helpers.
pub trait Record {
    /// The Rust value the settable fields are set on (the struct's first
    /// field).
    type Inner;
    /// Python class name.
    const NAME: &'static str;
    /// Fields shown by `__repr__`.
    const REPR_FIELDS: &'static [&'static str];
    /// The settable field names, in declaration order.
    const KEYWORDS: &'static [&'static str];
    /// The settable fields a keyword constructor may omit
    /// (`#[optional = "…"]`), in declaration order.
    const OPTIONAL_KEYWORDS: &'static [&'static str];

    /// Sets the field `name` of `inner` from a Python value; `false` when
    /// `name` is no settable field.
    ///
    /// # Errors
    /// The field's converter's `TypeError`/`InputError`, naming the field.
    fn set_field(inner: &mut Self::Inner, name: &str, obj: &Bound<'_, PyAny>) -> PyResult<bool>;
}

/// `Name(field=repr(value), ...)` for the `REPR_FIELDS` of `dict`.
pub fn repr_of<R: Record>(dict: &Bound<'_, PyDict>) -> PyResult<String> {
    let mut body = Vec::with_capacity(R::REPR_FIELDS.len());
    for name in R::REPR_FIELDS {
        let value = dict.get_item(name)?.map_or_else(
            || Ok("None".to_owned()),
            |v| v.repr().map(|r| r.to_string()),
        )?;
        body.push(format!("{name}={value}"));
    }
    Ok(format!("{}({})", R::NAME, body.join(", ")))
}

/// Python's hash of the values of `dict` as one tuple, with lists (the
/// threshold table) turned into tuples.
pub fn hash_values(dict: &Bound<'_, PyDict>) -> PyResult<isize> {
    let py = dict.py();
    let mut values = Vec::with_capacity(dict.len());
    for value in dict.values().iter() {
        values.push(hashable(&value)?);
    }
    PyTuple::new(py, values)?.hash()
}

/// `value`, or for a list a tuple of its (hashable) items.
fn hashable<'py>(value: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    match value.cast::<PyList>() {
        Ok(list) => {
            let items = list
                .iter()
                .map(|item| hashable(&item))
                .collect::<PyResult<Vec<_>>>()?;
            Ok(PyTuple::new(value.py(), items)?.into_any())
        }
        Err(_) => Ok(value.clone()),
    }
}

/// Generates a frozen pyclass with its getters, `to_dict`, `__repr__` and
/// keyword setters from one list of fields (module docs).
///
/// ```ignore
/// py_record! {
///     /// Class docs.
///     #[pyclass(name = "Vehicle", module = "aes._core", frozen)]
///     #[derive(Clone, PartialEq)]
///     pub struct PyVehicle { pub inner: Vehicle }
///     name = "Vehicle";
///     // Every settable field a keyword of `__new__` (`required`: except the
///     // `#[optional]` ones, which take the base's value; `defaults`: all
///     // optional) and of `replace`, on a copy of the base, then validated.
///     keywords(required = PyVehicle::passenger_car(), validate = Vehicle::validate);
///     // or, for a class with its own `#[new]`: `replace = all_fields;`
///     value {
///         eq;                        // __eq__ by value
///         hash;                      // __hash__ of the field values
///         /// Pickle support: ...
///         pickle;                    // __getnewargs_ex__: (), to_dict()
///     }
///     fields(s, py) {
///         /// Total mass m, kg.
///         mass_kg: f64 = s.inner.mass_kg => real;
///         /// Steering setpoint delay, s (a keyword that may be omitted).
///         #[optional = "the preset's value"]
///         steering_delay_s: f64 = s.inner.steering_delay_s => real;
///     }
///     hidden { }
///     derived {
///         /// Wheelbase l = a + b, m.
///         wheelbase_m: f64 = s.inner.wheelbase_m();
///     }
///     methods { /* #[staticmethod] passenger_car, from_toml, ... */ }
/// }
/// ```
macro_rules! py_record {
    (
        $(#[$cattr:meta])*
        pub struct $ty:ident { $(pub $sfield:ident : $sty:ty),* $(,)? }
        name = $pyname:literal;
        $(keywords($kwmode:ident $(= $kwdefault:expr)?, validate = $validate:expr);)?
        $($(#[doc = $rdoc:literal])* replace = $replace:ident;)?
        $(value { $( $(#[doc = $vdoc:literal])* $vflag:ident; )* })?
        fields($s:ident, $py:ident) {
            $(
                $(#[doc = $doc:literal])*
                $(#[stub = $stub:literal])?
                $(#[optional = $optional:literal])?
                $name:ident : $fty:ty = $get:expr $(=> $set:path)?;
            )*
        }
        $(hidden {
            $(
                $(#[doc = $hdoc:literal])*
                $(#[stub = $hstub:literal])?
                $hname:ident : $hty:ty = $hget:expr;
            )*
        })?
        $(derived {
            $(
                $(#[doc = $ddoc:literal])*
                $(#[stub = $dstub:literal])?
                $dname:ident : $dty:ty = $dget:expr;
            )*
        })?
        methods { $($methods:tt)* }
    ) => {
        $crate::record::py_record!(@struct
            [$($kwmode $(= $kwdefault)?)?] $pyname $s $py
            { $(#[$cattr])* pub struct $ty { $(pub $sfield : $sty),* } }
            $( [$name $fty [$get] [$($set)?] [$($doc)*] [$($optional)?]] )*
        );

        $crate::record::py_record!(@replace_stub [$($replace)?] $ty
            $( [$name $fty [$($stub)?]] )*
            $($( [$hname $hty [$($hstub)?]] )*)?
        );

        impl $crate::record::Record for $ty {
            type Inner = $crate::record::py_record!(@inner $($sty),*);
            const NAME: &'static str = $pyname;
            const REPR_FIELDS: &'static [&'static str] = &[$(stringify!($name)),*];
            const KEYWORDS: &'static [&'static str] = &[$($(
                $crate::record::py_record!(@name $name $set),
            )?)*];
            const OPTIONAL_KEYWORDS: &'static [&'static str] = &[$($(
                $crate::record::py_record!(@optional_name $name $optional),
            )?)*];

            #[allow(unused_variables)]
            fn set_field(
                inner: &mut Self::Inner,
                name: &str,
                obj: &Bound<'_, PyAny>,
            ) -> PyResult<bool> {
                $($(
                    if name == stringify!($name) {
                        inner.$name = $set(stringify!($name), obj)?;
                        return Ok(true);
                    }
                )?)*
                Ok(false)
            }
        }

        impl $ty {
            /// The fields as a dict (also the keywords that rebuild the value).
            fn field_dict<'py>(&self, $py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
                let $s = self;
                let dict = pyo3::types::PyDict::new($py);
                $( dict.set_item(stringify!($name), { let v: $fty = $get; v })?; )*
                $($( dict.set_item(stringify!($hname), { let v: $hty = $hget; v })?; )*)?
                Ok(dict)
            }

            /// Python's hash of the field values (lists as tuples), consistent
            /// with `==` (`-0.0` and `0.0` hash alike).
            #[allow(dead_code)]
            fn field_hash(&self, py: Python<'_>) -> PyResult<isize> {
                $crate::record::hash_values(&self.field_dict(py)?)
            }
        }

        $crate::record::py_record!(@methods $ty $s $py
            [
                $([getter [$($doc)*] [$($stub)?] $name [$fty] [$get]])*
                $($([getter [$($hdoc)*] [$($hstub)?] $hname [$hty] [$hget]])*)?
                $($([getter [$($ddoc)*] [$($dstub)?] $dname [$dty] [$dget]])*)?
                [written {
                    /// The fields as a dict.
                    #[gen_stub(override_return_type(type_repr = "dict[str, typing.Any]", imports = ("typing",)))]
                    #[allow(clippy::wrong_self_convention)]
                    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyDict>> {
                        self.field_dict(py)
                    }

                    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
                        $crate::record::repr_of::<Self>(&self.field_dict(py)?)
                    }

                    $($methods)*
                }]
                $([keywords $kwmode [$($kwdefault)?] [$validate]])?
                $([replace $replace [$($rdoc)*]])?
                $($([$vflag [$($vdoc)*]])*)?
            ]
            {}
        );
    };

    (@inner $first:ty $(, $rest:ty)*) => { $first };
    (@name $name:ident $set:path) => { stringify!($name) };
    (@optional_name $name:ident $optional:literal) => { stringify!($name) };

    // The `#[pymethods]` block: the getters and the written methods, then
    // one method group per item of the declaration (munched one by one).
    (@methods $ty:ident $s:ident $py:ident [] { $($body:tt)* }) => {
        #[pyo3_stub_gen::derive::gen_stub_pymethods]
        #[pymethods]
        impl $ty {
            $($body)*
        }
    };
    // A getter with the field's doc (and stub type).
    (@methods $ty:ident $s:ident $py:ident
        [[getter [$($doc:literal)*] [$($stub:literal)?] $name:ident [$fty:ty] [$get:expr]] $($rest:tt)*]
        { $($body:tt)* }) => {
        $crate::record::py_record!(@methods $ty $s $py [$($rest)*] {
            $($body)*

            $(#[doc = $doc])*
            #[getter]
            $(#[gen_stub(override_return_type(type_repr = $stub, imports = ("typing", "numpy", "numpy.typing")))])?
            #[allow(unused_variables)]
            fn $name(&self, $py: Python<'_>) -> PyResult<$fty> {
                let $s = self;
                Ok($get)
            }
        });
    };
    // `to_dict`, `__repr__` and the methods written in the declaration.
    (@methods $ty:ident $s:ident $py:ident [[written { $($written:tt)* }] $($rest:tt)*]
        { $($body:tt)* }) => {
        $crate::record::py_record!(@methods $ty $s $py [$($rest)*] { $($body)* $($written)* });
    };
    // `keywords(...)`: `__new__(**fields)` on the base, `replace(**changes)`
    // on the value, both validated.
    (@methods $ty:ident $s:ident $py:ident [[keywords $kwmode:ident [$kwdefault:expr] [$validate:expr]] $($rest:tt)*]
        { $($body:tt)* }) => {
        $crate::record::py_record!(@methods $ty $s $py [$($rest)*] {
            $($body)*

            #[new]
            #[pyo3(signature = (**fields), text_signature = None)]
            #[gen_stub(skip)]
            fn new(fields: Option<&Bound<'_, pyo3::types::PyDict>>) -> PyResult<Self> {
                let base = $kwdefault;
                let require_all = $crate::record::py_record!(@require_all $kwmode);
                $crate::config::apply_keywords::<Self>(&base.inner, fields, require_all, $validate)
                    .map(|inner| Self { inner })
            }

            #[pyo3(signature = (**changes))]
            #[gen_stub(skip)]
            fn replace(&self, changes: Option<&Bound<'_, pyo3::types::PyDict>>) -> PyResult<Self> {
                $crate::config::apply_keywords::<Self>(&self.inner, changes, false, $validate)
                    .map(|inner| Self { inner })
            }
        });
    };
    // `replace = all_fields`: the constructor called with the fields and the
    // changes as keywords (so it validates them).
    (@methods $ty:ident $s:ident $py:ident [[replace all_fields [$($rdoc:literal)*]] $($rest:tt)*] { $($body:tt)* }) => {
        $crate::record::py_record!(@methods $ty $s $py [$($rest)*] {
            $($body)*

            $(#[doc = $rdoc])*
            #[pyo3(signature = (**changes))]
            #[gen_stub(skip)]
            fn replace<'py>(
                slf: &Bound<'py, Self>,
                changes: Option<&Bound<'py, pyo3::types::PyDict>>,
            ) -> PyResult<Bound<'py, PyAny>> {
                let kwargs = slf.get().field_dict(slf.py())?;
                if let Some(changes) = changes {
                    kwargs.update(changes.as_mapping())?;
                }
                slf.get_type().call((), Some(&kwargs))
            }
        });
    };
    (@methods $ty:ident $s:ident $py:ident [[eq []] $($rest:tt)*] { $($body:tt)* }) => {
        $crate::record::py_record!(@methods $ty $s $py [$($rest)*] {
            $($body)*

            #[gen_stub(skip)]
            fn __eq__(
                &self,
                #[gen_stub(override_type(type_repr = "object", imports = ()))] other: &Bound<'_, PyAny>,
            ) -> bool {
                other.cast::<Self>().is_ok_and(|o| self == o.get())
            }
        });
    };
    (@methods $ty:ident $s:ident $py:ident [[hash []] $($rest:tt)*] { $($body:tt)* }) => {
        $crate::record::py_record!(@methods $ty $s $py [$($rest)*] {
            $($body)*

            fn __hash__(&self, py: Python<'_>) -> PyResult<isize> {
                self.field_hash(py)
            }
        });
    };
    (@methods $ty:ident $s:ident $py:ident [[pickle [$($pdoc:literal)*]] $($rest:tt)*] { $($body:tt)* }) => {
        $crate::record::py_record!(@methods $ty $s $py [$($rest)*] {
            $($body)*

            $(#[doc = $pdoc])*
            #[gen_stub(override_return_type(type_repr = "tuple[tuple[()], dict[str, typing.Any]]", imports = ("typing",)))]
            fn __getnewargs_ex__<'py>(
                &self,
                py: Python<'py>,
            ) -> PyResult<(Bound<'py, pyo3::types::PyTuple>, Bound<'py, pyo3::types::PyDict>)> {
                Ok((pyo3::types::PyTuple::empty(py), self.field_dict(py)?))
            }
        });
    };
    (@require_all required) => { true };
    (@require_all defaults) => { false };

    // The struct: without keyword constructor, as written; with one, its
    // docstring starts with the signature (`help()` and `inspect.signature`
    // read it) and ends with the keyword list, and the stubs of `__new__` and
    // `replace` list one keyword per field.
    (@struct [] $pyname:literal $s:ident $py:ident { $($item:tt)* } $($fields:tt)*) => {
        #[pyo3_stub_gen::derive::gen_stub_pyclass]
        $($item)*
    };
    (@struct [$kwmode:ident $(= $kwdefault:expr)?] $pyname:literal $s:ident $py:ident
        { $(#[$cattr:meta])* pub struct $ty:ident { $($body:tt)* } }
        $( [$name:ident $fty:ty [$get:expr] [$($set:path)?] [$($doc:literal)*] [$($optional:literal)?]] )*
    ) => {
        #[pyo3_stub_gen::derive::gen_stub_pyclass]
        #[doc = concat!(
            $pyname, "(*, ",
            $($crate::record::py_record!(@sig $kwmode $name [$($optional)?] $($set)?),)*
            ")\n--\n"
        )]
        $(#[$cattr])*
        #[doc = ""]
        #[doc = $crate::record::py_record!(@kwhead $kwmode)]
        $(#[doc = $crate::record::py_record!(@kwline $name [$($doc)*] [$($optional)?] $($set)?)])*
        pub struct $ty { $($body)* }

        $crate::record::py_record!(@stubs $ty $kwmode [$($kwdefault)?] $s $py
            $( [$name $fty [$get] [$($optional)?] $($set)?] )*);
    };
    (@sig $kwmode:ident $name:ident [$($optional:literal)?]) => { "" };
    (@sig $kwmode:ident $name:ident [$optional:literal] $set:path) => {
        concat!(stringify!($name), "=..., ")
    };
    (@sig required $name:ident [] $set:path) => { concat!(stringify!($name), ", ") };
    (@sig defaults $name:ident [] $set:path) => { concat!(stringify!($name), "=..., ") };
    (@kwhead required) => { "Every field is a required keyword argument:" };
    (@kwhead defaults) => {
        "Every field is an optional keyword argument (default: the standard value):"
    };
    (@kwline $name:ident [$($doc:literal)*] [$($optional:literal)?]) => { "" };
    (@kwline $name:ident [$($doc:literal)*] [] $set:path) => {
        concat!("- ``", stringify!($name), "``:", $($doc),*)
    };
    (@kwline $name:ident [$($doc:literal)*] [$optional:literal] $set:path) => {
        concat!("- ``", stringify!($name), "``:", $($doc,)* " Optional (default: ", $optional, ").")
    };

    // Stubs of `__new__(**fields)` and `replace(**changes)` with one keyword
    // per settable field (the runtime takes `**kwargs` to name the argument
    // in every error message itself).
    (@stubs $ty:ident $kwmode:ident $kwdefault:tt $s:ident $py:ident
        $( [$name:ident $fty:ty [$get:expr] $optional:tt $($set:path)?] )*) => {
        $crate::record::py_record!(@submit $ty [
            $crate::record::py_record!(@method $ty "__new__" New "" [$($(
                $crate::record::py_record!(@keyword
                    $crate::record::py_record!(@name $name $set),
                    <$fty as pyo3_stub_gen::PyStubType>::type_input,
                    $crate::record::py_record!(
                        @default $kwmode $kwdefault $optional $s $py [$fty] [$get]
                    )
                ),
            )?)*]),
            $crate::record::py_record!(@method $ty "replace" Instance
                "A validated copy with the given fields changed." [$($(
                $crate::record::py_record!(@keyword
                    $crate::record::py_record!(@name $name $set),
                    <$fty as pyo3_stub_gen::PyStubType>::type_input,
                    $crate::record::py_record!(@ellipsis)
                ),
            )?)*]),
        ]);
    };
    // `replace(**changes)` of a class whose constructor has an explicit
    // signature: the stub lists every field as an optional keyword.
    (@replace_stub [] $($rest:tt)*) => {};
    (@replace_stub [all_fields] $ty:ident $( [$name:ident $fty:ty [$($stub:literal)?]] )*) => {
        $crate::record::py_record!(@submit $ty [
            $crate::record::py_record!(@method $ty "replace" Instance
                "A validated copy with the given fields changed (the constructor's keywords)." [$(
                $crate::record::py_record!(@keyword
                    stringify!($name),
                    $crate::record::py_record!(@type_info [$($stub)?] $fty),
                    $crate::record::py_record!(@ellipsis)
                ),
            )*]),
        ]);
    };
    // One stub registration of extra methods of `$ty`.
    (@submit $ty:ident [$($method:expr),* $(,)?]) => {
        pyo3_stub_gen::inventory::submit! {
            pyo3_stub_gen::type_info::PyMethodsInfo {
                struct_id: std::any::TypeId::of::<$ty>,
                attrs: &[],
                getters: &[],
                setters: &[],
                methods: &[$($method),*],
                file: file!(),
                line: line!(),
                column: column!(),
            }
        }
    };
    // The stub of one method returning `$ty`, with keyword-only parameters.
    (@method $ty:ident $name:literal $kind:ident $doc:literal [$($param:expr),* $(,)?]) => {
        pyo3_stub_gen::type_info::MethodInfo {
            name: $name,
            parameters: &[$($param),*],
            r#return: <$ty as pyo3_stub_gen::PyStubType>::type_output,
            doc: $doc,
            r#type: pyo3_stub_gen::type_info::MethodType::$kind,
            is_async: false,
            deprecated: None,
            type_ignored: None,
            is_overload: false,
        }
    };
    (@keyword $name:expr, $type_info:expr, $default:expr) => {
        pyo3_stub_gen::type_info::ParameterInfo {
            name: $name,
            kind: pyo3_stub_gen::type_info::ParameterKind::KeywordOnly,
            type_info: $type_info,
            default: $default,
        }
    };
    (@type_info [] $fty:ty) => { <$fty as pyo3_stub_gen::PyStubType>::type_input };
    (@type_info [$stub:literal] $fty:ty) => {{
        fn type_info() -> pyo3_stub_gen::TypeInfo {
            pyo3_stub_gen::TypeInfo {
                name: $stub.to_owned(),
                source_module: None,
                import: ["typing", "numpy", "numpy.typing"]
                    .into_iter()
                    .map(Into::into)
                    .collect(),
                type_refs: Default::default(),
            }
        }
        type_info
    }};
    (@default $kwmode:ident $kwdefault:tt [$optional:literal] $s:ident $py:ident [$fty:ty] [$get:expr]) => {
        $crate::record::py_record!(@ellipsis)
    };
    (@default required $kwdefault:tt [] $s:ident $py:ident [$fty:ty] [$get:expr]) => {
        pyo3_stub_gen::type_info::ParameterDefault::None
    };
    (@default defaults [$kwdefault:expr] [] $s:ident $py:ident [$fty:ty] [$get:expr]) => {
        pyo3_stub_gen::type_info::ParameterDefault::Expr {
            value: {
                fn value() -> String {
                    Python::attach(|$py| {
                        let $s = &$kwdefault;
                        let v: $fty = $get;
                        v.into_pyobject($py)
                            .map_err(Into::<PyErr>::into)
                            .and_then(|v| v.repr().map(|r| r.to_string()))
                            .unwrap_or_else(|_| "...".to_owned())
                    })
                }
                value
            },
            source_module: None,
        }
    };
    (@ellipsis) => {
        pyo3_stub_gen::type_info::ParameterDefault::Expr {
            value: {
                fn value() -> String {
                    "...".to_owned()
                }
                value
            },
            source_module: None,
        }
    };
}

pub(crate) use py_record;
