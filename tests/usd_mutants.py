"""The mutation fuzzer's USD part (tests/mutants.py takes its seeds and mutations): a stage
written here as text, without lighteditor code (a mesh with normals, colours, texture
coordinates and a UsdPreviewSurface with a texture beside it; a Cube, a Sphere and a
Cylinder; a PointInstancer; a variant set; a reference to a second layer and a payload of
it; rect, sphere and distant lights; a camera), as .usda, as .usdc (usd-core's own crate
writer) and as a .usdz package, and mutations of them.

Mutations: of the .usda's text (numbers set to odd values, arrays cut or lengthened against
their counts, lines deleted, repeated or swapped, asset paths pointing at /dev/zero, at a
missing file, at the layer itself (a loop) or outside the folder, tokens set to nonsense,
upAxis and metersPerUnit absurd, inputs set to values of the wrong type, many prims), and
of the bytes of every file (mutants._bytes, and 8-byte words set to all ones)."""

from __future__ import annotations

import random
import re
from pathlib import Path

PART = """#usda 1.0
(
    defaultPrim = "Part"
)

def Xform "Part"
{
    def Cube "box"
    {
        double size = 0.5
        color3f[] primvars:displayColor = [(0.2, 0.4, 0.8)]
        double3 xformOp:translate = (0, 0.25, 2)
        uniform token[] xformOpOrder = ["xformOp:translate"]
    }
}
"""

STAGE = """#usda 1.0
(
    defaultPrim = "World"
    metersPerUnit = 1
    upAxis = "Z"
)

def Xform "World" (
    variants = {
        string look = "plain"
    }
    prepend variantSets = "look"
)
{
    def Mesh "floor" (
        prepend apiSchemas = ["MaterialBindingAPI"]
    )
    {
        int[] faceVertexCounts = [4, 3]
        int[] faceVertexIndices = [0, 1, 2, 3, 0, 2, 4]
        normal3f[] normals = [(0, 0, 1), (0, 0, 1), (0, 0, 1), (0, 0, 1), (0, 0, 1)] (
            interpolation = "vertex"
        )
        point3f[] points = [(-2, -2, 0), (2, -2, 0), (2, 2, 0), (-2, 2, 0), (0, -3, 0)]
        color3f[] primvars:displayColor = [(0.8, 0.7, 0.6)]
        texCoord2f[] primvars:st = [(0, 0), (1, 0), (1, 1), (0, 1), (0.5, 0)] (
            interpolation = "vertex"
        )
        uniform token subdivisionScheme = "none"
        rel material:binding = </World/Looks/paint>
    }

    def Sphere "ball"
    {
        double radius = 0.5
        double3 xformOp:translate = (1, 0, 0.5)
        uniform token[] xformOpOrder = ["xformOp:translate"]
    }

    def Cylinder "post"
    {
        double height = 2
        double radius = 0.2
        uniform token axis = "Z"
        double3 xformOp:translate = (-1, 1, 1)
        uniform token[] xformOpOrder = ["xformOp:translate"]
    }

    def PointInstancer "crowd"
    {
        int[] protoIndices = [0, 0, 0]
        point3f[] positions = [(0, -1, 0), (0.6, -1, 0), (1.2, -1, 0)]
        float3[] scales = [(1, 1, 1), (0.5, 0.5, 0.5), (1, 2, 1)]
        quath[] orientations = [(1, 0, 0, 0), (0.7071, 0, 0, 0.7071), (1, 0, 0, 0)]
        int64[] invisibleIds = [2]
        rel prototypes = </World/crowd/protos/pebble>

        def Scope "protos"
        {
            def Cube "pebble"
            {
                double size = 0.2
            }
        }
    }

    def "part" (
        prepend references = @part.usda@
    )
    {
    }

    def "later" (
        prepend payload = @part.usda@</Part>
    )
    {
        double3 xformOp:translate = (0, 0, 1)
        uniform token[] xformOpOrder = ["xformOp:translate"]
    }

    def Scope "Looks"
    {
        def Material "paint"
        {
            token outputs:surface.connect = </World/Looks/paint/surface.outputs:surface>

            def Shader "surface"
            {
                uniform token info:id = "UsdPreviewSurface"
                color3f inputs:diffuseColor.connect = </World/Looks/paint/tex.outputs:rgb>
                float inputs:metallic = 0
                float inputs:roughness = 0.4
                token outputs:surface
            }

            def Shader "tex"
            {
                uniform token info:id = "UsdUVTexture"
                asset inputs:file = @tex.png@
                float2 inputs:st.connect = </World/Looks/paint/st.outputs:result>
                float3 outputs:rgb
            }

            def Shader "st"
            {
                uniform token info:id = "UsdPrimvarReader_float2"
                string inputs:varname = "st"
                float2 outputs:result
            }
        }
    }
    variantSet "look" = {
        "plain" {
            over "ball"
            {
                color3f[] primvars:displayColor = [(0.9, 0.1, 0.1)]
            }
        }
        "tall" {
            over "post"
            {
                double height = 4
            }
        }
    }
}

def Xform "Lights"
{
    def RectLight "panel"
    {
        float inputs:intensity = 20
        float inputs:width = 1
        float inputs:height = 0.5
        double3 xformOp:translate = (0, 0, 3)
        uniform token[] xformOpOrder = ["xformOp:translate"]
    }

    def SphereLight "bulb"
    {
        float inputs:intensity = 30
        float inputs:radius = 0.1
        color3f inputs:color = (1, 0.9, 0.8)
        double3 xformOp:translate = (2, 2, 2)
        uniform token[] xformOpOrder = ["xformOp:translate"]
    }

    def DistantLight "sun"
    {
        float inputs:intensity = 2
        float3 xformOp:rotateXYZ = (45, 0, 30)
        uniform token[] xformOpOrder = ["xformOp:rotateXYZ"]
    }
}

def Camera "view"
{
    float focalLength = 35
    float verticalAperture = 20.25
    float2 clippingRange = (0.1, 100)
    double3 xformOp:translate = (0, -8, 3)
    float3 xformOp:rotateXYZ = (70, 0, 0)
    uniform token[] xformOpOrder = ["xformOp:translate", "xformOp:rotateXYZ"]
}
"""

USD_MODELS = ("model.usda", "model.usdc", "model.usdz")


def usd_seeds(tmp: Path, png: bytes) -> dict[str, dict[str, bytes]]:
    """The stage as text (with its part and texture beside it), as a crate file (the part
    flattened in) and as a .usdz package of that crate file and the texture."""
    from pxr import Sdf, Usd

    folder = tmp / "usd_seed"
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "model.usda").write_text(STAGE)
    (folder / "part.usda").write_text(PART)
    (folder / "tex.png").write_bytes(png)
    flat = Usd.Stage.Open(str(folder / "model.usda")).Flatten()
    flat.Export(str(folder / "model.usdc"), args={"format": "usdc"})
    usdc = (folder / "model.usdc").read_bytes()
    z = Sdf.ZipFileWriter.CreateNew(str(folder / "model.usdz"))
    z.AddFile(str(folder / "model.usdc"), "model.usdc")
    z.AddFile(str(folder / "tex.png"), "tex.png")
    z.Save()
    assert Sdf.Layer.FindOrOpen(str(folder / "model.usdz")) is not None
    return {"stage_usda": {"model.usda": STAGE.encode(), "part.usda": PART.encode(), "tex.png": png},
            "stage_usdc": {"model.usdc": usdc, "tex.png": png},
            "stage_usdz": {"model.usdz": (folder / "model.usdz").read_bytes()}}


_NUMBERS = ["-1", "0", "1e400", "-1e400", "nan", "inf", "2147483648", "4294967300", "1000000000000",
            "0.0000001", "-0.0", "3", "7"]
_ASSETS = ["@/dev/zero@", "@missing.usda@", "@model.usda@", "@../outside.usda@", "@part.usda@</Nowhere>",
           "@@", "@/proc/self/mem@", "@tex.png@", "@" + "a" * 3000 + "@"]
_TOKENS = ['"nonsense"', '""', '"X"', '"leftHanded"', '"faceVarying"', '"uniform"', '"constant"',
           '"invisible"', '"guide"', '"catmullClark"']
_WRONG = ["[1, 2]", "(1, 2, 3)", '"text"', "true", "[]", "[(1, 2)]", "None"]


def _text(rng: random.Random, text: str) -> str:
    kind = rng.choice(["number", "number", "array", "line", "asset", "token", "stage", "wrong", "many"])
    try:
        return _edit(rng, text, kind)
    except IndexError:                    # (nothing of that kind in this layer: a line edit instead)
        return _edit(rng, text, "line")


def _edit(rng: random.Random, text: str, kind: str) -> str:
    lines = text.split("\n")
    if kind == "number":
        spots = [m.span() for m in re.finditer(r"(?<![\w.])-?\d+(\.\d+)?(e-?\d+)?", text)]
        a, b = rng.choice(spots)
        return text[:a] + rng.choice(_NUMBERS) + text[b:]
    if kind == "array":
        spots = [m for m in re.finditer(r"\[([^\[\]]*)\]", text) if m.group(1).strip()]
        m = rng.choice(spots)
        items = [x for x in re.split(r",\s*(?![^()]*\))", m.group(1))]
        op = rng.choice(["cut", "grow", "empty", "one"])
        if op == "cut":
            items = items[:rng.randrange(len(items))]
        elif op == "grow":
            items = items + [rng.choice(items) for _ in range(rng.randint(1, 5))]
        elif op == "empty":
            items = []
        else:
            items = items[:1]
        return text[:m.start()] + "[" + ", ".join(items) + "]" + text[m.end():]
    if kind == "line":
        i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
        op = rng.choice(["delete", "repeat", "swap"])
        if op == "delete":
            del lines[i]
        elif op == "repeat":
            lines.insert(i, lines[j])
        else:
            lines[i], lines[j] = lines[j], lines[i]
        return "\n".join(lines)
    if kind == "asset":
        spots = [m.span() for m in re.finditer(r"@[^@\n]*@(</\w+>)?", text)]
        a, b = rng.choice(spots)
        return text[:a] + rng.choice(_ASSETS) + text[b:]
    if kind == "token":
        spots = [m.span() for m in re.finditer(r'"[A-Za-z]+"', text)]
        a, b = rng.choice(spots)
        return text[:a] + rng.choice(_TOKENS) + text[b:]
    if kind == "stage":
        key = rng.choice(["upAxis", "metersPerUnit", "defaultPrim"])
        value = rng.choice(['"Q"', "0", "-1", "1e300", "nan", '"Nowhere"', '"Z"'])
        return re.sub(rf"{key} = [^\n]*", f"{key} = {value}", text, count=1) if key in text else \
            text.replace("(\n", f"(\n    {key} = {value}\n", 1)
    if kind == "wrong":
        spots = [m.span(2) for m in re.finditer(r"(inputs:\w+|radius|size|height|points|xformOp:\w+) = ([^\n]*)", text)]
        a, b = rng.choice(spots)
        return text[:a] + rng.choice(_WRONG) + text[b:]
    n = rng.choice([500, 2000])              # many prims (each a Cube: drawn, 12 triangles each)
    many = "\n".join(f'def Cube "c{k}"\n{{\n    double size = 0.01\n}}' for k in range(n))
    return text + "\n" + many + "\n"


def _words(rng: random.Random, data: bytes) -> bytes:
    d = bytearray(data)
    for _ in range(rng.randint(1, 3)):
        at = rng.randrange(max(1, len(d) // 8)) * 8
        d[at:at + 8] = b"\xff" * 8
    return bytes(d)


def usd_mutate(rng: random.Random, files: dict[str, bytes], name: str, flip) -> dict[str, bytes]:
    """One mutant of a USD seed: its text edited (a .usda), or bytes flipped (``flip``:
    mutants._bytes) or words set to all ones in one of its files."""
    out = dict(files)
    kind = rng.choice(["text", "text", "text", "bytes", "words"] if name == "model.usda" else ["bytes", "words"])
    if kind == "text":
        target = rng.choice([name, name, name, "part.usda"])
        out[target] = _text(rng, files[target].decode()).encode()
    else:
        target = rng.choice([n for n in sorted(files) if n != "tex.png"] + [name])
        out[target] = flip(rng, files[target]) if kind == "bytes" else _words(rng, files[target])
    return out
