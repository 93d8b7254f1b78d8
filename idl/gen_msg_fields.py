#!/usr/bin/python3
"""Generate kairos/dds/msg_fields.hpp, the field lists of the wire contract,
from idl/kairos.idl.

The IDL is the one place a message field is spelled. This header turns it into
X-macros the C++ side is built from:

  KAIROS_MSG_TYPES(X)          X(Struct) for every struct, in IDL order
                               (a nested struct comes before its users)
  KAIROS_MSG_FIELDS_<S>(X)     X(S, field) for every field of S, in IDL order
  KAIROS_MSG_MEMBERS_<S>       the member declarations of the plain C++ struct
                               (std::array for IDL arrays), value-initialised
                               unless the field's comment says "C++ default {..}"

It understands exactly what kairos.idl uses: modules, @final / @key
annotations, structs of primitive, nested-struct and one-dimensional array
fields. Anything else is an error naming the line, so the generator never
silently drops a field.

usage: gen_msg_fields.py <kairos.idl> <output.hpp>
"""
import re
import sys

PRIMITIVES = {
    "boolean": "bool",
    "char": "char",
    "octet": "std::uint8_t",
    "int8": "std::int8_t",
    "uint8": "std::uint8_t",
    "int16": "std::int16_t",
    "uint16": "std::uint16_t",
    "int32": "std::int32_t",
    "uint32": "std::uint32_t",
    "int64": "std::int64_t",
    "uint64": "std::uint64_t",
    "short": "std::int16_t",
    "unsigned short": "std::uint16_t",
    "long": "std::int32_t",
    "unsigned long": "std::uint32_t",
    "long long": "std::int64_t",
    "unsigned long long": "std::uint64_t",
    "float": "float",
    "double": "double",
}

IDENT = r"[A-Za-z_][A-Za-z0-9_]*"
FIELD_RE = re.compile(
    r"^(?P<ann>(?:@\w+\s+)*)(?P<type>unsigned\s+long\s+long|unsigned\s+long|unsigned\s+short|long\s+long|"
    + IDENT + r")\s+(?P<name>" + IDENT + r")\s*(?:\[\s*(?P<n>\d+)\s*\])?\s*;$")
DEFAULT_RE = re.compile(r"C\+\+ default (\{[^}]*\}|\S+)")


class IdlError(Exception):
    pass


def parse(path):
    """Returns [(struct_name, [(idl_type, name, extent or None, default or None)])]."""
    structs = []
    current = None
    depth_modules = 0
    with open(path, encoding="utf-8") as f:
        lines = f.readlines()
    for lineno, raw in enumerate(lines, 1):
        code, _, comment = raw.partition("//")
        code = code.strip()
        where = f"{path}:{lineno}"
        if not code:
            continue
        if current is None:
            if re.fullmatch(r"module\s+" + IDENT + r"\s*\{", code):
                depth_modules += 1
            elif re.fullmatch(r"\}\s*;", code) and depth_modules > 0:
                depth_modules -= 1
            elif re.fullmatch(r"@final", code):
                pass
            elif m := re.fullmatch(r"(?:@final\s+)?struct\s+(" + IDENT + r")\s*\{", code):
                current = (m.group(1), [])
            else:
                raise IdlError(f"{where}: unsupported IDL construct '{code}' "
                               "(gen_msg_fields.py handles modules and @final structs only; extend it first)")
            continue
        if re.fullmatch(r"\}\s*;", code):
            if not current[1]:
                raise IdlError(f"{where}: struct {current[0]} has no fields")
            structs.append(current)
            current = None
            continue
        m = FIELD_RE.match(code)
        if not m:
            raise IdlError(f"{where}: unsupported field declaration '{code}' "
                           "(only primitive, nested-struct and one-dimensional array fields are generated)")
        idl_type = " ".join(m.group("type").split())
        known = {s for s, _ in structs}
        if idl_type not in PRIMITIVES and idl_type not in known:
            raise IdlError(f"{where}: unknown type '{idl_type}' (a nested struct must be declared before its use; "
                           "strings and sequences are not allowed on the kairos wire)")
        for ann in m.group("ann").split():
            if ann != "@key":
                raise IdlError(f"{where}: unsupported field annotation {ann}")
        d = DEFAULT_RE.search(comment)
        extent = int(m.group("n")) if m.group("n") else None
        if extent == 0:
            raise IdlError(f"{where}: zero-length array {m.group('name')}")
        current[1].append((idl_type, m.group("name"), extent, d.group(1) if d else None))
    if current is not None:
        raise IdlError(f"{path}: struct {current[0]} is not closed")
    if not structs:
        raise IdlError(f"{path}: no struct found")
    return structs


def cpp_type(idl_type, extent):
    base = PRIMITIVES.get(idl_type, idl_type)
    return f"std::array<{base}, {extent}>" if extent is not None else base


def render(structs, idl_name):
    out = [
        f"// Generated from {idl_name} by idl/gen_msg_fields.py at build time: do not edit.",
        "// The field lists of every kairos wire message; see kairos/dds/messages.hpp.",
        "#pragma once",
        "",
        "#include <array>",
        "#include <cstdint>",
        "",
        "#define KAIROS_MSG_TYPES(X) " + " ".join(f"X({s})" for s, _ in structs),
        "",
    ]
    for s, fields in structs:
        out.append(f"#define KAIROS_MSG_FIELDS_{s}(X) " + " ".join(f"X({s}, {f[1]})" for f in fields))
        members = []
        for idl_type, name, extent, default in fields:
            members.append(f"  {cpp_type(idl_type, extent)} {name}{default if default else '{}'};")
        out.append(f"#define KAIROS_MSG_MEMBERS_{s} \\")
        out.append(" \\\n".join(members))
        out.append("")
    return "\n".join(out) + "\n"


def main(argv):
    if len(argv) != 3:
        print("usage: gen_msg_fields.py <kairos.idl> <output.hpp>", file=sys.stderr)
        return 3
    try:
        text = render(parse(argv[1]), argv[1].rsplit("/", 1)[-1])
    except (IdlError, OSError) as e:
        print(f"gen_msg_fields.py: {e}", file=sys.stderr)
        return 1
    # Rewrite only on change, so an IDL comment edit does not rebuild everything.
    try:
        with open(argv[2], encoding="utf-8") as f:
            if f.read() == text:
                return 0
    except OSError:
        pass
    with open(argv[2], "w", encoding="utf-8") as f:
        f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
