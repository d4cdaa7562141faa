#!/usr/bin/env python3
"""The layering check: a layer includes only headers of what it links.

Reads the link graph CMake generates (tests/layers/CMakeLists.txt writes it at configure time from
the targets' SOURCES, LINK_LIBRARIES, INTERFACE_LINK_LIBRARIES and INTERFACE_INCLUDE_DIRECTORIES)
and every #include of every checked target: its sources, the headers beside them (private
headers) and the public headers it owns (fdi/<layer>/... in its include directories, or
fdi_<layer>.h at their root). Fails, naming file:line, when

  1. a file includes a header of a layer (or of a third-party library, table THIRD_PARTY) that
     its target does not see: neither linked directly nor reached through the PUBLIC
     (interface) links of what it links;
  2. a public header includes a header of something that is not in the target's interface
     (linked PRIVATE: the target's users would not see it);
  3. a file includes a private header (beside the sources) of another target;
  4. a target links a third-party library directly that none of its files uses, or links it
     PUBLIC while no public header exposes it (link it PRIVATE);
  5. a file calls into the `detail` namespace of another layer's public header (a kernel shared
     across layers must be public API or live in the layer below);
  6. the project's link graph has a cycle, a leaf (runtime, solvers) links a project target, or a
     target links a project target that LINK_ORDER (below: the one table of the layer order)
     does not put before it; a checked library or executable missing from LINK_ORDER fails too.

A quoted include is resolved beside the including file first; when that file lies in a target's
include directory ("../../include/fdi/a/a.h"), it is that target's header and rules 1, 2 and 5
apply as to <fdi/a/a.h>.

Tests and benchmarks (targets marked TEST in the graph: the executables of tests/unit/ and
bench/) are checked by rules 1, 3, 4 and 5 on their own files (sources and the headers beside
them; rule 5 lets a test use the detail:: names of the layers it links directly): a test
includes only headers of what its target links (fdi_test_support counts: GoogleTest, core and
tests/support/) or finds in the include directories it adds itself (INCLUDE_DIRECTORIES, never
a layer's public or private headers that way). They may link any layer (rule 6 does not apply),
and the shared headers of tests/support/ and the helper headers of other folders they include
are not checked themselves.

Floors, so that a broken graph writer cannot pass silently: --require-targets (every target the
build defines from a glob of the source tree) must each be in the graph and checked, and
--min-files N: the checked targets other than tests must hold at least N source files (exit 2).

LAPACK has no header here: a file "uses" it when it declares a Fortran routine (extern "C" and a
name like dgges_). Exit status: 0 clean, 1 violations (listed), 2 bad arguments or graph.

  check_layers.py --graph <build>/layers/link_graph.txt [--root <source dir>]
                  [--require-targets t1,t2,...] [--min-files N]
"""

import argparse
import os
import re
import sys
from collections import defaultdict

# Third-party libraries: include spelling (regex on the path inside <> or "") -> the CMake link
# items that provide it (any of them).
THIRD_PARTY = [
    (re.compile(r"^(unsupported/)?Eigen/"), "Eigen", {"Eigen3::Eigen"}),
    (re.compile(r"^toml\+\+/"), "toml++", {"tomlplusplus::tomlplusplus"}),
    (re.compile(r"^nlohmann/"), "nlohmann_json", {"nlohmann_json::nlohmann_json"}),
    (re.compile(r"^nlopt\.hp?p?$"), "NLopt", {"NLopt::nlopt", "NLopt::nlopt_cxx"}),
    (re.compile(r"^(coin(-or)?/)?Ip[A-Z]\w*\.h(pp)?$"), "Ipopt", {"PkgConfig::IPOPT"}),
    (re.compile(r"^(suitesparse/)?cs\.h$"), "CXSparse", {"SuiteSparse::CXSparse"}),
    (re.compile(r"^(suitesparse/)?SuiteSparse_config\.h$"), "SuiteSparse_config", {"SuiteSparse::Config"}),
    (re.compile(r"^CLI/"), "CLI11", {"CLI11::CLI11"}),
    (re.compile(r"^(lapacke|lapack)\.h$"), "LAPACK", {"LAPACK::LAPACK"}),
    (re.compile(r"^(gtest|gmock)/"), "GoogleTest", {"GTest::gtest", "GTest::gmock", "GTest::gtest_main"}),
    (re.compile(r"^benchmark/"), "Google Benchmark", {"benchmark::benchmark"}),
    (re.compile(r"^pybind11/"), "pybind11", {"pybind11::module", "pybind11::headers", "pybind11::pybind11"}),
    (re.compile(r"^mpi\.h$"), "MPI", {"MPI::MPI_C"}),
]
# The layer order (rule 6), the one table of it: target -> the project targets it may link
# directly; what those may link is allowed too (transitively). "*": anything of the project.
# Main chain: core, model, analysis, nullspace, synthesis, selection, export, evaluation. Side
# layers: estimation (after analysis), structure (after model), arr (after estimation). Leaves:
# solvers and the runtime link nothing of the project (fdi_error, the header-only input-error type
# in lib/runtime/error, is the runtime's own and below everything). tools/fdi and python/ link everything.
LINK_ORDER = {
    "fdi_error": [],
    "fdi_runtime": ["fdi_error"],
    "fdi_solvers": [],
    "fdi_core": ["fdi_error"],
    "fdi_model": ["fdi_core"],
    "fdi_analysis": ["fdi_model"],
    "fdi_nullspace": ["fdi_analysis"],
    "fdi_synthesis": ["fdi_nullspace", "fdi_solvers"],
    "fdi_selection": ["fdi_synthesis"],
    "fdi_export": ["fdi_selection", "fdi_runtime"],
    "fdi_evaluation": ["fdi_export"],
    "fdi_estimation": ["fdi_analysis", "fdi_runtime"],
    "fdi_structure": ["fdi_model"],
    "fdi_arr": ["fdi_estimation"],
    "fdi_runtime_cgen": ["fdi_runtime"],     # the runtime's own executables
    "fdi_runtime_example": ["fdi_runtime"],
    "fdi": "*",                              # tools/fdi
    "fdi_python": "*",                       # python/: the module fdi._fdi, a consumer like tools/fdi
}
LEAVES = {"fdi_runtime", "fdi_solvers", "fdi_error"}
LAPACK_ITEMS = {"LAPACK::LAPACK"}
# A Fortran LAPACK/BLAS routine declared in an extern "C" block (dgges_, dtrsyl_, ...).
FORTRAN_DECL = re.compile(r"\b[sdcz][a-z]{3,5}_\s*\(")

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]')
SOURCE_EXT = (".c", ".cc", ".cpp", ".cxx")
HEADER_EXT = (".h", ".hh", ".hpp", ".hxx")
KEYWORDS = {"if", "for", "while", "switch", "return", "sizeof", "decltype", "alignof", "alignas",
            "static_assert", "operator", "noexcept", "requires", "template", "explicit", "catch",
            "throw", "typeid", "static_cast", "const_cast", "reinterpret_cast", "dynamic_cast"}


def fail(msg):
    print("check_layers: " + msg, file=sys.stderr)
    sys.exit(2)


def split_list(value):
    """A CMake list, with genex brackets respected ($<A:x;y> stays one item)."""
    items, depth, cur = [], 0, ""
    for i, ch in enumerate(value):
        if ch == "<" and i > 0 and value[i - 1] == "$":
            depth += 1
        elif ch == ">" and depth > 0:
            depth -= 1
        if ch == ";" and depth == 0:
            items.append(cur)
            cur = ""
        else:
            cur += ch
    items.append(cur)
    return [x for x in items if x]


def link_item(item):
    """(name, link_only) of a link item; None for items that carry no target (flags, $<INSTALL_INTERFACE>)."""
    link_only = False
    while True:
        m = re.fullmatch(r"\$<(\w+):(.*)>", item, re.S)
        if not m:
            break
        kind, inner = m.group(1), m.group(2)
        if kind == "LINK_ONLY":
            link_only = True
        elif kind in ("BUILD_INTERFACE", "BUILD_LOCAL_INTERFACE"):
            pass
        else:
            return None  # INSTALL_INTERFACE, conditions: not part of this build's include graph
        item = inner
    if item.startswith("-") or "$<" in item:
        return None
    return item, link_only


def include_dirs(value):
    dirs = []
    for item in split_list(value):
        m = re.fullmatch(r"\$<(BUILD_INTERFACE|BUILD_LOCAL_INTERFACE):(.*)>", item)
        if m:
            dirs += [d for d in m.group(2).split(";") if d]
        elif "$<" not in item:
            dirs.append(item)
    return [os.path.normpath(d) for d in dirs]


class Graph:
    """The targets as CMake sees them; aliases resolved (fdi::core -> fdi_core)."""

    def __init__(self, path):
        self.props = defaultdict(dict)
        self.alias = {}
        self.checked = []
        self.tests = set()
        self.order = None
        self.leaves = set()
        self.root = os.getcwd()
        with open(path, encoding="utf-8") as f:
            for n, line in enumerate(f, 1):
                line = line.rstrip("\n")
                if not line or line.startswith("#"):
                    continue
                parts = line.split("\t")
                if len(parts) != 3:
                    fail(f"{path}:{n}: expected <target> TAB <property> TAB <value>")
                t, prop, value = parts
                if prop == "ALIAS":
                    self.alias[t] = value
                elif prop == "CHECK":
                    self.checked.append(t)
                elif prop == "TEST":
                    self.tests.add(t)
                elif prop == "MAY_LINK":  # a hand-written graph (the fixture) brings its own order
                    self.order = self.order if self.order is not None else {}
                    self.order[t] = "*" if value == "*" else split_list(value)
                elif prop == "LEAF":
                    self.leaves.add(t)
                else:
                    self.props[t][prop] = value

    def name(self, item):
        return self.alias.get(item, item)

    def link_order(self):
        """(order, leaves): the fixture's own (MAY_LINK, LEAF lines) or the project's table."""
        if self.order is not None:
            return self.order, self.leaves
        return LINK_ORDER, LEAVES

    def is_project(self, t):
        """A target of this build (not imported): it has properties and no IMPORTED line."""
        return t in self.props and "IMPORTED" not in self.props[t]

    def links(self, t, prop):
        """[(name, link_only)] of a link property of t."""
        out = []
        for item in split_list(self.props.get(t, {}).get(prop, "")):
            li = link_item(item)
            if li:
                out.append((self.name(li[0]), li[1]))
        return out

    def interface_closure(self, roots):
        """Everything whose usage requirements reach a user of `roots` (PUBLIC links, transitively)."""
        seen, stack = set(), list(roots)
        while stack:
            t = stack.pop()
            if t in seen:
                continue
            seen.add(t)
            stack += [n for n, only in self.links(t, "INTERFACE_LINK_LIBRARIES") if not only]
        return seen

    def visible(self, t):
        """What t's own files may include: t, its direct links and their interfaces."""
        return self.interface_closure([t] + [n for n, _ in self.links(t, "LINK_LIBRARIES")])

    def interface(self, t):
        return self.interface_closure([t])

    def own_include_dirs(self, t):
        """A test's own include directories (INCLUDE_DIRECTORIES, recorded for TEST targets)."""
        dirs = include_dirs(self.props.get(t, {}).get("INCLUDE_DIRECTORIES", ""))
        return [d if os.path.isabs(d) else os.path.normpath(os.path.join(self.root, d)) for d in dirs]

    def include_dirs(self, t):
        """Relative directories (a hand-written graph) are relative to the source root."""
        dirs = include_dirs(self.props.get(t, {}).get("INTERFACE_INCLUDE_DIRECTORIES", ""))
        return [d if os.path.isabs(d) else os.path.normpath(os.path.join(self.root, d)) for d in dirs]


def strip_comments(text):
    """The text with comments and string/char literals blanked (newlines kept, so lines still count)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif c == '"' and text.startswith('R"', i - 1) and (i < 2 or not text[i - 2].isalnum()):
            m = re.match(r'"([^(\s]*)\(', text[i:])
            end = text.find(")" + (m.group(1) if m else "") + '"', i)
            j = n if end < 0 else end + len(m.group(1) if m else "") + 2
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            j = min(j + 1, n)
            out.append(c + " " * (j - i - 2) + c if j - i >= 2 else text[i:j])
            i = j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def includes(text):
    """[(line, delim, path)] of the #include lines outside comments."""
    found, in_block = [], False
    for n, line in enumerate(text.splitlines(), 1):
        if in_block:
            end = line.find("*/")
            if end < 0:
                continue
            line, in_block = line[end + 2:], False
        m = INCLUDE.match(line)
        if m:
            found.append((n, m.group(1), m.group(2)))
        s = re.sub(r"/\*.*?\*/", "", line.split("//")[0])
        if "/*" in s:
            in_block = True
    return found


def detail_names(text):
    """Names declared directly in a `namespace detail` (or detail::x) block of a header."""
    code = strip_comments(text)
    names = set()
    for m in re.finditer(r"\bnamespace\s+(?:\w+::)*detail(?:::\w+)*\s*\{", code):
        depth, paren, i = 1, 0, m.end()
        start = i
        while i < len(code) and depth > 0:
            ch = code[i]
            if ch == "{":
                depth += 1
            elif ch == "}":
                depth -= 1
            elif ch == "(":
                if depth == 1 and paren == 0:
                    w = re.search(r"(\w+)\s*$", code[start:i])
                    if w and w.group(1) not in KEYWORDS and not w.group(1)[0].isdigit():
                        names.add(w.group(1))
                paren += 1
            elif ch == ")":
                paren -= 1
            i += 1
        block = code[start:i]
        names.update(re.findall(r"\b(?:struct|class|union|enum(?:\s+class)?)\s+(\w+)", block))
        names.update(re.findall(r"\busing\s+(\w+)\s*=", block))
    return names


class Checker:
    def __init__(self, graph, root):
        self.g = graph
        self.root = os.path.normpath(root)
        self.violations = []
        self.notes = []
        self.text_cache = {}
        self.closure_cache = {}

    def rel(self, path):
        r = os.path.relpath(path, self.root)
        return path if r.startswith("..") else r

    def text(self, path):
        if path not in self.text_cache:
            with open(path, encoding="utf-8", errors="replace") as f:
                self.text_cache[path] = f.read()
        return self.text_cache[path]

    def sources(self, t):
        out = []
        for s in split_list(self.g.props[t].get("SOURCES", "")):
            if "$<" in s:
                continue
            p = os.path.normpath(s if os.path.isabs(s) else os.path.join(self.root, s))
            if p.startswith(self.root + os.sep) and os.path.isfile(p):
                out.append(p)
        return sorted(set(out))

    def private_headers(self, t):
        dirs = {os.path.dirname(s) for s in self.sources(t)}
        return sorted(os.path.join(d, f) for d in dirs for f in os.listdir(d) if f.endswith(HEADER_EXT))

    def public_headers(self, t):
        out = []
        short = t[len("fdi_"):] if t.startswith("fdi_") else None
        for d in self.g.include_dirs(t):
            if not os.path.isdir(d) or not short:
                continue
            top = os.path.join(d, "fdi_" + short + ".h")
            if os.path.isfile(top):
                out.append(top)
            sub = os.path.join(d, "fdi", short)
            for base, _, files in os.walk(sub):
                out += [os.path.join(base, f) for f in files if f.endswith(HEADER_EXT)]
        return sorted(set(out))

    def owner_of_private(self):
        owner = defaultdict(set)
        for t in self.g.checked:
            for h in self.private_headers(t) + self.sources(t):
                owner[h].add(t)
        return owner

    def resolve(self, including, delim, path):
        """(kind, owner, resolved path): kind 'fdi' (a target's header), 'third' or None."""
        for rx, label, items in THIRD_PARTY:
            if rx.search(path):
                return "third", (label, items), None
        cands = []
        if delim == '"':
            local = os.path.normpath(os.path.join(os.path.dirname(including), path))
            if os.path.isfile(local):
                # Inside a target's include directory ("../../include/fdi/a/a.h"): that target's
                # header, spelled as from its include directory.
                for t in sorted(self.g.props):
                    if "IMPORTED" in self.g.props[t]:
                        continue
                    for d in self.g.include_dirs(t):
                        if local.startswith(d + os.sep):
                            spelled = os.path.relpath(local, d).replace(os.sep, "/")
                            kind, owner, resolved = self.resolve(including, "<", spelled)
                            if kind in ("fdi", "ambiguous"):
                                return kind, owner, resolved
                return "local", None, local
        for t in self.g.props:
            if "IMPORTED" in self.g.props[t]:
                continue  # system libraries: known by THIRD_PARTY only
            for d in self.g.include_dirs(t):
                p = os.path.normpath(os.path.join(d, path))
                if os.path.isfile(p):
                    cands.append((t, p))
        if not cands:
            return None, None, None
        parts = path.split("/")
        for t, p in cands:
            short = t[len("fdi_"):] if t.startswith("fdi_") else None
            if short and ((len(parts) > 2 and parts[0] == "fdi" and parts[1] == short) or path == "fdi_" + short + ".h"):
                return "fdi", t, p
        owners = {t for t, _ in cands}
        if len(owners) == 1:
            return "fdi", owners.pop(), cands[0][1]
        return "ambiguous", sorted(owners), cands[0][1]

    def link_site(self, t, item):
        """file:line of the CMakeLists.txt line that links `item` to t (best effort: the target's
        directory, the line naming both the layer and the item)."""
        d = self.g.props[t].get("SOURCE_DIR", "")
        cm = os.path.join(d if os.path.isabs(d) else os.path.join(self.root, d), "CMakeLists.txt")
        if not os.path.isfile(cm):
            return t
        short = t[len("fdi_"):] if t.startswith("fdi_") else t
        lines = self.text(cm).splitlines()
        for want_layer in (True, False):
            for n, line in enumerate(lines, 1):
                code = line.split("#")[0]
                if item in code and (not want_layer or re.search(r"\b(fdi_)?" + re.escape(short) + r"\b", code)):
                    return f"{self.rel(cm)}:{n}"
        return f"{self.rel(cm)}:1"

    def closure(self, header):
        """The header and every project header it includes, transitively."""
        if header in self.closure_cache:
            return self.closure_cache[header]
        self.closure_cache[header] = {header}  # cycles (include guards) end here
        out = {header}
        for _, delim, path in includes(self.text(header)):
            kind, _, resolved = self.resolve(header, delim, path)
            if kind in ("fdi", "local") and resolved:
                out |= self.closure(resolved)
        self.closure_cache[header] = out
        return out

    def add(self, path, line, msg):
        self.violations.append(f"{self.rel(path)}:{line}: {msg}")

    def project_links(self, t):
        """[(name, spelling)] of t's direct links to project targets (PRIVATE, PUBLIC, INTERFACE)."""
        out = []
        for prop in ("LINK_LIBRARIES", "INTERFACE_LINK_LIBRARIES"):
            for item in split_list(self.g.props.get(t, {}).get(prop, "")):
                li = link_item(item)
                if li and self.g.is_project(self.g.name(li[0])) and self.g.name(li[0]) != t:
                    if all(self.g.name(li[0]) != n for n, _ in out):
                        out.append((self.g.name(li[0]), li[0]))
        return out

    def check_links(self):
        """Rule 6: no cycle among the project's targets; each link goes down the layer order."""
        order, leaves = self.g.link_order()

        def allowed(t):
            seen, stack = set(), list(order.get(t, []))
            while stack:
                u = stack.pop()
                if u not in seen:
                    seen.add(u)
                    stack += [] if order.get(u) == "*" else list(order.get(u, []))
            return seen

        for t in self.g.checked:
            if t in self.g.tests:
                continue
            if t not in order:
                self.violations.append(f"{self.link_site(t, t)}: target {t} is not in the layer order "
                                       f"(LINK_ORDER of scripts/check_layers.py): add it there")
                continue
            if order[t] == "*":
                continue
            ok = allowed(t)
            for u, spelled in self.project_links(t):
                if u in ok:
                    continue
                where = self.link_site(t, spelled)
                if t in leaves:
                    self.violations.append(f"{where}: target {t} is a leaf and links {u}: a leaf links "
                                           f"nothing of the project")
                else:
                    self.violations.append(f"{where}: target {t} links {u}, which the layer order does "
                                           f"not put before it (it may link {', '.join(sorted(ok)) or 'nothing'})")

        # Cycles: strongly connected components of the project's link graph (Tarjan).
        nodes = sorted(t for t in self.g.props if self.g.is_project(t))
        edges = {t: sorted(u for u, _ in self.project_links(t)) for t in nodes}
        index, low, on, stack, comps = {}, {}, set(), [], []

        def visit(v):
            index[v] = low[v] = len(index)
            stack.append(v)
            on.add(v)
            for w in edges[v]:
                if w not in index:
                    visit(w)
                    low[v] = min(low[v], low[w])
                elif w in on:
                    low[v] = min(low[v], index[w])
            if low[v] == index[v]:
                comp = []
                while True:
                    w = stack.pop()
                    on.discard(w)
                    comp.append(w)
                    if w == v:
                        break
                comps.append(sorted(comp))

        for v in nodes:
            if v not in index:
                visit(v)
        for comp in comps:
            if len(comp) < 2:
                continue
            # The shortest cycle through the first member, by breadth-first search inside comp.
            start, prev, queue = comp[0], {}, [comp[0]]
            while queue and start not in prev:
                v = queue.pop(0)
                for w in edges[v]:
                    if w in comp and w not in prev:
                        prev[w] = v
                        queue.append(w)
            path, v = [start], prev[start]
            while v != start:
                path.append(v)
                v = prev[v]
            path = [start] + path[:0:-1] + [start]
            spelled = dict(self.project_links(start))[path[1]]
            self.violations.append(f"{self.link_site(start, spelled)}: link cycle "
                                   f"{' -> '.join(path)}: the layers must form an order")

    def check(self):
        self.check_links()
        private_owner = self.owner_of_private()
        details = {}  # header -> (target, detail names)
        for t in self.g.checked:
            for h in self.public_headers(t):
                names = detail_names(self.text(h))
                if names:
                    details[h] = (t, names)

        for t in self.g.checked:
            vis, iface = self.g.visible(t), self.g.interface(t)
            direct = {n for n, _ in self.g.links(t, "LINK_LIBRARIES")}
            public = set(self.public_headers(t))
            files = sorted(set(self.sources(t) + self.private_headers(t)) | public)
            used_third = defaultdict(lambda: {"any": False, "public": False})
            for f in files:
                text = self.text(f)
                is_public = f in public
                code = None
                if 'extern "C"' in text:
                    code = strip_comments(text)
                    m = FORTRAN_DECL.search(code)
                    if m:
                        for item in LAPACK_ITEMS:
                            used_third[item]["any"] = True
                            used_third[item]["public"] |= is_public
                        if not LAPACK_ITEMS & vis:
                            self.add(f, code.count("\n", 0, m.start()) + 1,
                                     f"target {t} declares LAPACK routines but does not link LAPACK::LAPACK")
                for line, delim, path in includes(text):
                    kind, owner, resolved = self.resolve(f, delim, path)
                    if t in self.g.tests and kind in (None, "fdi") and (kind is None or owner not in self.g.checked):
                        # A test or benchmark sees the folders it adds itself (tests/support, a test
                        # folder's plant headers); never a layer's headers that way.
                        found = [os.path.normpath(os.path.join(d, path)) for d in self.g.own_include_dirs(t)
                                 if os.path.isfile(os.path.join(d, path))]
                        if found:
                            if not private_owner.get(found[0], set()) - self.g.tests:
                                continue
                            kind, owner, resolved = "local", None, found[0]  # a layer's private header
                    if kind == "third":
                        label, items = owner
                        for item in items & set(n for n, _ in self.g.links(t, "LINK_LIBRARIES")):
                            used_third[item]["any"] = True
                            used_third[item]["public"] |= is_public
                        if not items & vis:
                            self.add(f, line, f"target {t} includes <{path}> ({label}) but does not link "
                                              f"{' or '.join(sorted(items))}")
                        elif is_public and not items & iface:
                            self.add(f, line, f"public header of {t} includes <{path}> ({label}), which "
                                              f"{t} links PRIVATE: link it PUBLIC or keep it out of the header")
                    elif kind == "local":
                        others = private_owner.get(resolved, set()) - {t}
                        if others and t not in private_owner.get(resolved, set()):
                            self.add(f, line, f"target {t} includes \"{path}\", a private header of "
                                              f"{', '.join(sorted(others))}")
                    elif kind == "fdi":
                        if owner == t:
                            pass
                        elif owner not in vis:
                            self.add(f, line, f"target {t} includes {path} of {owner}, which it does not link")
                        elif is_public and owner not in iface:
                            self.add(f, line, f"public header of {t} includes {path} of {owner}, which {t} "
                                              f"links PRIVATE")
                    elif kind == "ambiguous":
                        self.add(f, line, f"{path} is found in the include directories of "
                                          f"{', '.join(owner)}: no single owner")
                    elif delim == '"':
                        self.add(f, line, f"\"{path}\" not found beside the file nor in any target's "
                                          f"include directories")

                # 5: a detail name of another target's public header this file includes (transitively).
                for h in sorted(self.closure(f) & details.keys()):
                    if details[h][0] == t or (t in self.g.tests and details[h][0] in direct):
                        continue  # a test may use the detail:: names of the layers it tests
                    code = code if code is not None else strip_comments(text)
                    for name in sorted(details[h][1]):
                        m = re.search(r"\b" + re.escape(name) + r"\b", code)
                        if m:
                            self.add(f, code.count("\n", 0, m.start()) + 1,
                                     f"target {t} uses {name}, declared in namespace detail of "
                                     f"{self.rel(h)} ({details[h][0]}): a kernel shared across layers "
                                     f"must be public API")

            for name, only in self.g.links(t, "LINK_LIBRARIES"):
                known = [lab for _, lab, items in THIRD_PARTY if name in items]
                if not known:
                    continue
                use = used_third[name]
                where = self.link_site(t, name)
                if not use["any"]:
                    self.violations.append(f"{where}: target {t} links {name} ({known[0]}) and none of its "
                                           f"files includes it")
                elif not use["public"] and any(n == name and not o for n, o in
                                               self.g.links(t, "INTERFACE_LINK_LIBRARIES")):
                    self.violations.append(f"{where}: target {t} links {name} ({known[0]}) PUBLIC, but no "
                                           f"public header includes it: link it PRIVATE")
        return sorted(set(self.violations), key=violation_key)


def violation_key(v):
    m = re.match(r"([^:]*):(\d+):", v)
    return (m.group(1), int(m.group(2)), v) if m else (v.split(":")[0], 0, v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--graph", required=True, help="link graph written by tests/layers/CMakeLists.txt")
    ap.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."),
                    help="source directory (default: the repository of this script)")
    ap.add_argument("--require-targets", default="",
                    help="targets (comma-separated) the graph must hold and check: a floor for the graph writer")
    ap.add_argument("--min-files", type=int, default=0,
                    help="the checked targets must hold at least this many source files")
    args = ap.parse_args()
    if not os.path.isfile(args.graph):
        fail(f"{args.graph}: no such file")
    g = Graph(args.graph)
    if not g.checked:
        fail(f"{args.graph}: no target to check (no CHECK lines)")
    root = os.path.abspath(args.root)
    g.root = root
    c = Checker(g, root)
    missing = [t for t in args.require_targets.split(",") if t and t not in g.checked]
    if missing:
        fail(f"{args.graph}: the graph does not check {', '.join(missing)} (a target the build defines): "
             f"the graph writer (tests/layers/CMakeLists.txt) missed it")
    nfiles = len({f for t in g.checked if t not in g.tests for f in c.sources(t)})
    if nfiles < args.min_files:
        fail(f"{args.graph}: the checked targets hold {nfiles} source files, fewer than the "
             f"{args.min_files} of the source tree: the graph writer (tests/layers/CMakeLists.txt) missed some")
    v = c.check()
    for line in v:
        print(line)
    ntests = len(g.tests & set(g.checked))
    print(f"check_layers: {len(g.checked) - ntests} targets"
          + (f" and {ntests} test/benchmark targets" if ntests else "")
          + (f", {nfiles} source files" if args.min_files else "")
          + f", {len(v)} violation(s)")
    return 1 if v else 0


if __name__ == "__main__":
    sys.exit(main())
