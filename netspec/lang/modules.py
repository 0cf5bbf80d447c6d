"""Module files: found, read and parsed once per resolve, like a preprocessor's includes.

Contract: `ModuleLoader.definitions(body, node, file, diag)` returns, for every module a body
declares under `modules:`, a `ModuleDef` (the module's spec, its source tree for positions, its
file and an identity key for cycle detection). Inline modules are their own definition. A file
is loaded and parsed once however often it is named; a missing file, a file that does not parse
and a network file named as a module are reported once each, at the `file:` that names them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ..diagnostics import Collector, NetspecError
from .parse import parse_document
from .source import Node, load_file
from .spec import ModuleDecl, ModuleSpec


@dataclass
class ModuleDef:
    name: str
    body: ModuleSpec | ModuleDecl
    node: Node
    file: str
    key: str  # identity for cycle detection


@dataclass
class ModuleLoader:
    loaded: dict[str, tuple[ModuleSpec, Node] | None] = field(default_factory=dict)

    def definitions(self, body: Any, node: Node, file: str, diag: Collector
                    ) -> dict[str, ModuleDef]:
        defs: dict[str, ModuleDef] = {}
        for name, decl in body.modules.items():
            decl_node = node.value["modules"].value[name]
            if decl.file is None:
                defs[name] = ModuleDef(name, decl, decl_node, file, f"{file}#{name}")
                continue
            path = Path(file).parent / decl.file
            key = str(path.resolve())
            if key not in self.loaded:
                self.loaded[key] = self._load(path, decl.file, decl_node.at(("file",))[0], diag)
            entry = self.loaded[key]
            if entry is not None:
                defs[name] = ModuleDef(name, entry[0], entry[1], str(path), key)
        return defs

    @staticmethod
    def _load(path: Path, written: str, span, diag: Collector):
        try:
            mnode = load_file(path)
            mspec = parse_document(mnode)
        except NetspecError as exc:
            if any(d.code == "file-not-found" for d in exc.diagnostics):
                diag.error("module-not-found", f"module file {written!r} not found (looked for "
                           f"{path})", span)
            else:
                diag.extend(exc.diagnostics)
            return None
        if not isinstance(mspec, ModuleSpec):
            diag.error("not-a-module", f"{written!r} is a network file, not a module file (a "
                       "module file has 'module: NAME')", span)
            return None
        return mspec, mnode
