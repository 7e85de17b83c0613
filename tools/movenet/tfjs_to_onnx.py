#!/usr/bin/python3
"""Converts a MoveNet SinglePose TensorFlow.js graph model to ONNX for OpenCV 4.6.

Usage: /usr/bin/python3 tools/movenet/tfjs_to_onnx.py [--portable] MODEL.json OUT.onnx

Reads the graph (modelTopology) and the weights (weightsManifest, float16
dequantised to float32), and writes:
  OUT.onnx         opset 11, NCHW, input "input" [1,3,S,S] RGB 0-255 float,
                   outputs, all with full static shapes (H = W = S/4):
                     heatmaps   [1,17,H,W]  sigmoid keypoint heatmaps
                     centre     [1,1,H,W]   sigmoid person-centre heatmap
                     regression [1,34,H,W]  (dy, dx) per keypoint from a centre cell, cells
                     offsets    [1,34,H,W]  (dy, dx) per keypoint inside its cell, cells
  OUT.decode.json  the constants of the model's own decoder (centre weighting
                   map, distance offset, coordinate scale), read from the graph.

The graph is cut at the four heads: MoveNet decodes them in-graph with ArgMax
and GatherNd, which OpenCV 4.6 cannot run; takeoff decodes them in C++
(src/takeoff/cue/). Only Debian's python3-onnx and python3-numpy are used.
The same input gives the same bytes (no time stamps, fixed order).

OpenCV 4.6 details the graph is shaped for (each verified against
TensorFlow.js by tests/cue/movenet_parity_test.cc):
  - ReLU6: OpenCV 4.6 rejects opset-11 Clip (bounds as inputs) and Min with a
    constant. The graph is first built and checked (onnx.checker) with
    ReLU6(x) = 6 - Relu(6 - Relu(x)) (exact up to one rounding of 6 - r);
    then, unless --portable, each such ReLU6 is written as one Clip with
    min/max attributes (the opset-6 form), which OpenCV 4.6 reads as its
    ReLU6 layer and fuses into the convolution (about 15 % faster, and
    exact). That file is for OpenCV: a strict opset-11 reader rejects it.
  - TF SAME padding puts the odd extra row/column at the bottom/right: such
    a Conv says auto_pad SAME_UPPER (the same rule), others explicit pads.
  - TF ResizeBilinear(half_pixel_centers) is ONNX Resize linear half_pixel.
"""

import argparse
import base64
import json
import os
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper

PREFIX = "StatefulPartitionedCall/"


class ConversionError(Exception):
    pass


def short(name):
    return name[len(PREFIX):] if name.startswith(PREFIX) else name


def tensor_name(ref):
    """'node:0' -> 'node'; control inputs ('^node') are not data."""
    if ref.startswith("^"):
        return None
    base, _, index = ref.partition(":")
    if index not in ("", "0"):
        raise ConversionError(f"output {ref} of a multi-output node is not supported")
    return base


def attr_ints(node, key):
    return [int(v) for v in node["attr"][key]["list"].get("i", [])]


def attr_str(node, key):
    return base64.b64decode(node["attr"][key]["s"]).decode()


def attr_strs(node, key):
    return [base64.b64decode(v).decode() for v in node["attr"][key]["list"].get("s", [])]


def load_weights(model, model_dir):
    """Name -> numpy array; float16-quantised tensors come back as float32."""
    weights = {}
    for group in model["weightsManifest"]:
        data = b"".join(open(os.path.join(model_dir, p), "rb").read() for p in group["paths"])
        offset = 0
        for spec in group["weights"]:
            shape = [int(d) for d in spec["shape"]]
            count = int(np.prod(shape)) if shape else 1
            quant = spec.get("quantization")
            if quant is not None:
                if quant.get("dtype") != "float16":
                    raise ConversionError(f"{spec['name']}: quantisation {quant.get('dtype')} not supported")
                array = np.frombuffer(data, dtype="<f2", count=count, offset=offset).astype(np.float32)
                offset += 2 * count
            else:
                dtype = {"float32": "<f4", "int32": "<i4"}.get(spec["dtype"])
                if dtype is None:
                    raise ConversionError(f"{spec['name']}: dtype {spec['dtype']} not supported")
                array = np.frombuffer(data, dtype=dtype, count=count, offset=offset)
                offset += 4 * count
            weights[spec["name"]] = array.reshape(shape)
        if offset != len(data):
            raise ConversionError(f"weights: {len(data)} bytes on disk, manifest describes {offset}")
    return weights


class Converter:
    def __init__(self, model, weights, portable):
        self.portable = portable
        self.nodes = {n["name"]: n for n in model["modelTopology"]["node"]}
        self.order = [n["name"] for n in model["modelTopology"]["node"]]
        self.weights = weights
        self.onnx_nodes = []
        self.initializers = []
        self.shape = {}  # tensor -> (C, H, W) in NCHW, batch 1
        self.alias = {}  # TF tensor -> ONNX tensor (identity ops)
        self.counter = 0

    # -- helpers ---------------------------------------------------------------
    def const(self, name):
        if name not in self.weights:
            raise ConversionError(f"{short(name)}: expected a constant")
        return self.weights[name]

    def is_const(self, name):
        return self.nodes[name]["op"] == "Const"

    def inputs(self, node):
        return [t for t in (tensor_name(r) for r in node.get("input", [])) if t is not None]

    def src(self, name):
        return self.alias.get(name, name)

    def add_init(self, array, hint):
        self.counter += 1
        name = f"{hint}/const{self.counter}"
        self.initializers.append(numpy_helper.from_array(np.ascontiguousarray(array), name))
        return name

    def emit(self, op, inputs, output, **attrs):
        self.onnx_nodes.append(helper.make_node(op, inputs, [output], name=output, **attrs))

    # -- which nodes the heads need --------------------------------------------
    def needed(self, outputs):
        seen = set()
        stack = list(outputs)
        while stack:
            name = stack.pop()
            if name in seen:
                continue
            seen.add(name)
            stack.extend(self.inputs(self.nodes[name]))
        return [n for n in self.order if n in seen and not self.is_const(n)]

    # -- ops -------------------------------------------------------------------
    def placeholder(self, node):
        dims = [int(d["size"]) for d in node["attr"]["shape"]["shape"]["dim"]]
        if len(dims) != 4 or dims[0] != 1 or dims[3] != 3 or dims[1] != dims[2]:
            raise ConversionError(f"input shape {dims}: expected [1,S,S,3]")
        self.size = dims[1]
        self.shape[node["name"]] = (3, dims[1], dims[2])
        self.alias[node["name"]] = "input"
        self.shape["input"] = self.shape[node["name"]]

    def identity(self, node):
        # Cast (int32 -> float), and the batch unstack/expand/squeeze of one image.
        (x,) = [t for t in self.inputs(node) if not self.is_const(t)]
        self.alias[node["name"]] = self.src(x)
        self.shape[node["name"]] = self.shape[x]

    def elementwise_const(self, node, op):
        a, b = self.inputs(node)
        if not self.is_const(b) or self.is_const(a):
            raise ConversionError(f"{short(node['name'])}: expected tensor {op} constant")
        value = self.const(b).astype(np.float32)
        if value.ndim == 4:
            value = value.transpose(0, 3, 1, 2)  # NHWC -> NCHW
        elif value.ndim != 0:
            raise ConversionError(f"{short(node['name'])}: constant of rank {value.ndim}")
        out = short(node["name"])
        self.emit(op, [self.src(a), self.add_init(value, out)], out)
        self.alias[node["name"]] = out
        self.shape[node["name"]] = self.shape[a]

    def add(self, node):
        a, b = self.inputs(node)
        if self.shape[a] != self.shape[b]:
            raise ConversionError(f"{short(node['name'])}: shapes {self.shape[a]} and {self.shape[b]}")
        out = short(node["name"])
        self.emit("Add", [self.src(a), self.src(b)], out)
        self.alias[node["name"]] = out
        self.shape[node["name"]] = self.shape[a]

    def unary(self, node, op):
        (x,) = self.inputs(node)
        out = short(node["name"])
        self.emit(op, [self.src(x)], out)
        self.alias[node["name"]] = out
        self.shape[node["name"]] = self.shape[x]

    def conv(self, node, depthwise):
        if attr_str(node, "data_format") != "NHWC":
            raise ConversionError(f"{short(node['name'])}: data_format {attr_str(node, 'data_format')}")
        if attr_ints(node, "dilations") not in ([], [1, 1, 1, 1]):
            raise ConversionError(f"{short(node['name'])}: dilated convolution")
        ins = self.inputs(node)
        x, w = ins[0], ins[1]
        fused = attr_strs(node, "fused_ops") if "fused_ops" in node.get("attr", {}) else []
        bias = None
        if fused:
            if fused[0] != "BiasAdd" or len(ins) != 3 or len(fused) > 2:
                raise ConversionError(f"{short(node['name'])}: fused ops {fused}")
            bias = self.const(ins[2]).astype(np.float32)
        activation = fused[1] if len(fused) == 2 else None
        if activation not in (None, "Relu", "Relu6"):
            raise ConversionError(f"{short(node['name'])}: activation {activation}")
        kernel = self.const(w).astype(np.float32)
        kh, kw, cin_k, cout_k = kernel.shape
        c, h, wd = self.shape[x]
        if depthwise:
            if cin_k != c or cout_k != 1:
                raise ConversionError(f"{short(node['name'])}: depthwise kernel {kernel.shape} on {c} channels")
            onnx_kernel = kernel.transpose(2, 3, 0, 1).reshape(c, 1, kh, kw)
            group, cout = c, c
        else:
            if cin_k != c:
                raise ConversionError(f"{short(node['name'])}: kernel {kernel.shape} on {c} channels")
            onnx_kernel = kernel.transpose(3, 2, 0, 1)
            group, cout = 1, cout_k
        strides = attr_ints(node, "strides")
        sh, sw = strides[1], strides[2]
        padding = attr_str(node, "padding")
        pads = []
        out_hw = []
        for size, k, s in ((h, kh, sh), (wd, kw, sw)):
            if padding == "SAME":
                out = -(-size // s)
                total = max((out - 1) * s + k - size, 0)
                pads.append((total // 2, total - total // 2))  # TF: the odd one at the end
            elif padding == "VALID":
                out = (size - k) // s + 1
                pads.append((0, 0))
            else:
                raise ConversionError(f"{short(node['name'])}: padding {padding}")
            out_hw.append(out)
        out = short(node["name"])
        conv_out = out if activation is None else out + "/conv"
        conv_inputs = [self.src(x), self.add_init(onnx_kernel, out)]
        if bias is not None:
            conv_inputs.append(self.add_init(bias, out))
        if pads[0][0] == pads[0][1] and pads[1][0] == pads[1][1]:
            padding_attrs = {"pads": [pads[0][0], pads[1][0], pads[0][1], pads[1][1]]}
        else:
            # TF's SAME with the odd row/column at the end is ONNX's SAME_UPPER;
            # OpenCV does it inside the convolution (explicit asymmetric pads
            # cost it a separate Padding layer, 4 % of the time).
            padding_attrs = {"auto_pad": "SAME_UPPER"}
        self.emit("Conv", conv_inputs, conv_out, kernel_shape=[kh, kw], strides=[sh, sw],
                  group=group, dilations=[1, 1], **padding_attrs)
        if activation == "Relu":
            self.emit("Relu", [conv_out], out)
        elif activation == "Relu6":
            six = self.add_init(np.array(6.0, dtype=np.float32), out)
            self.emit("Relu", [conv_out], out + "/relu")
            self.emit("Sub", [six, out + "/relu"], out + "/flip")
            self.emit("Relu", [out + "/flip"], out + "/flip_relu")
            self.emit("Sub", [six, out + "/flip_relu"], out)
        self.alias[node["name"]] = out
        self.shape[node["name"]] = (cout, out_hw[0], out_hw[1])

    def resize(self, node):
        a = node.get("attr", {})
        if a.get("align_corners", {}).get("b", False) or not a.get("half_pixel_centers", {}).get("b", False):
            raise ConversionError(f"{short(node['name'])}: only half-pixel-centred bilinear resize")
        x, size = self.inputs(node)
        th, tw = [int(v) for v in self.const(size)]
        c, h, w = self.shape[x]
        out = short(node["name"])
        roi = self.add_init(np.zeros([0], dtype=np.float32), out)
        scales = self.add_init(np.array([1, 1, th / h, tw / w], dtype=np.float32), out)
        self.emit("Resize", [self.src(x), roi, scales], out, mode="linear",
                  coordinate_transformation_mode="half_pixel")
        self.alias[node["name"]] = out
        self.shape[node["name"]] = (c, th, tw)

    # -- the whole graph -------------------------------------------------------
    def convert(self):
        def node(name):
            full = PREFIX + name
            if full not in self.nodes:
                raise ConversionError(f"graph has no node {name}: not a MoveNet SinglePose graph")
            return self.nodes[full]

        # The four heads, found where the in-graph decoder reads them.
        heads = {
            "heatmaps": node("Sigmoid")["name"],
            "centre": node("Sigmoid_1")["name"],
            "regression": self.inputs(node("GatherNd"))[0],
            "offsets": self.inputs(node("GatherNd_1"))[0],
        }
        for key, scope in (("regression", "kpt_regress"), ("offsets", "kpt_offset")):
            if scope not in heads[key]:
                raise ConversionError(f"{key} head {short(heads[key])} is not in scope {scope}")
        for name in self.needed(heads.values()):
            n = self.nodes[name]
            op = n["op"]
            if op == "Placeholder":
                self.placeholder(n)
            elif op in ("Cast", "Unpack", "ExpandDims", "Squeeze"):
                self.identity(n)
            elif op == "Sub":
                self.elementwise_const(n, "Sub")
            elif op == "Mul":
                self.elementwise_const(n, "Mul")
            elif op == "AddV2":
                self.add(n)
            elif op == "_FusedConv2D":
                self.conv(n, depthwise=False)
            elif op in ("FusedDepthwiseConv2dNative", "DepthwiseConv2dNative"):
                self.conv(n, depthwise=True)
            elif op == "ResizeBilinear":
                self.resize(n)
            elif op == "Sigmoid":
                self.unary(n, "Sigmoid")
            else:
                raise ConversionError(f"{short(name)}: op {op} not supported")

        s = self.size
        cells = s // 4
        expected = {"heatmaps": (17, cells, cells), "centre": (1, cells, cells),
                    "regression": (34, cells, cells), "offsets": (34, cells, cells)}
        outputs = []
        for key, tf_name in heads.items():
            if self.shape[tf_name] != expected[key]:
                raise ConversionError(f"{key}: shape {self.shape[tf_name]}, expected {expected[key]}")
            self.emit("Identity", [self.src(tf_name)], key)
            outputs.append(helper.make_tensor_value_info(key, TensorProto.FLOAT, [1, *expected[key]]))

        graph = helper.make_graph(
            self.onnx_nodes, "movenet_singlepose",
            [helper.make_tensor_value_info("input", TensorProto.FLOAT, [1, 3, s, s])],
            outputs, self.initializers)
        model = helper.make_model(graph, producer_name="takeoff tools/movenet/tfjs_to_onnx.py",
                                  producer_version="1", opset_imports=[helper.make_opsetid("", 11)])
        model.ir_version = 6
        onnx.checker.check_model(model)
        if not self.portable:
            clip_relu6(model.graph)

        # The in-graph decoder's constants, so that C++ decodes exactly as it does.
        centre_weight = self.const(self.inputs(node("truediv_2"))[1]).astype(np.float32)
        distance_offset = self.const(self.inputs(node("add_5"))[1]).astype(np.float32)
        coordinate_scale = self.const(self.inputs(node("mul_2"))[1]).astype(np.float32)
        if centre_weight.shape != (cells, cells, 1) or distance_offset.shape != () \
                or coordinate_scale.shape != (1, 1, 1, 2):
            raise ConversionError("decoder constants have unexpected shapes")
        # What the C++ decoding assumes of the graph: distances use the cell's
        # row and column index, and the regression/offset channels are (dy, dx)
        # pairs per keypoint (reshaped to [17, 2] and unstacked on axis 1).
        y_grid = self.const(self.inputs(node("sub_5"))[0])
        x_grid = self.const(self.inputs(node("sub_6"))[0])
        rows, cols = np.meshgrid(np.arange(cells), np.arange(cells), indexing="ij")
        if not (np.array_equal(y_grid[..., 0], rows) and np.array_equal(x_grid[..., 0], cols)):
            raise ConversionError("the decoder's distance grids are not the cell indices")
        if list(self.const(self.inputs(node("Reshape_6"))[1])) != [17, -1] \
                or node("unstack_1")["attr"]["axis"]["i"] != "1":
            raise ConversionError("the regression head is not (dy, dx) per keypoint")
        decode = {
            "format": "takeoff-movenet-decode/1",
            "input_size": s,
            "heatmap_size": cells,
            "keypoints": 17,
            "distance_offset": float(distance_offset),
            "coordinate_scale": [float(v) for v in coordinate_scale.ravel()],
            "centre_weight": [float(v) for v in centre_weight.ravel()],
        }
        return model, decode


def clip_relu6(graph):
    """Rewrites each Relu, Sub(6, .), Relu, Sub(6, .) chain as Clip(0, 6) with attributes."""
    nodes = list(graph.node)
    out = []
    i = 0
    while i < len(nodes):
        n = nodes[i]
        if n.op_type == "Relu" and n.output[0].endswith("/relu"):
            chain = nodes[i:i + 4]
            if [c.op_type for c in chain] != ["Relu", "Sub", "Relu", "Sub"]:
                raise ConversionError(f"{n.name}: ReLU6 chain not found")
            out.append(helper.make_node("Clip", [n.input[0]], [chain[3].output[0]],
                                        name=chain[3].output[0], min=0.0, max=6.0))
            i += 4
        else:
            out.append(n)
            i += 1
    used = {name for node in out for name in node.input}
    keep = [t for t in graph.initializer if t.name in used]
    del graph.node[:]
    graph.node.extend(out)
    del graph.initializer[:]
    graph.initializer.extend(keep)


def write_atomic(path, data):
    tmp = path + ".tmp"
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--portable", action="store_true",
                        help="write ReLU6 in standard opset-11 ops (slower in OpenCV 4.6)")
    parser.add_argument("model_json")
    parser.add_argument("out_onnx")
    args = parser.parse_args()
    try:
        with open(args.model_json) as f:
            model = json.load(f)
        if model.get("format") != "graph-model":
            raise ConversionError("not a TensorFlow.js graph model")
        weights = load_weights(model, os.path.dirname(os.path.abspath(args.model_json)))
        onnx_model, decode = Converter(model, weights, args.portable).convert()
    except (OSError, ValueError, KeyError, ConversionError, onnx.checker.ValidationError) as e:
        print(f"tfjs_to_onnx: {args.model_json}: {e}", file=sys.stderr)
        return 1
    write_atomic(args.out_onnx, onnx_model.SerializeToString())
    stem = args.out_onnx[:-5] if args.out_onnx.endswith(".onnx") else args.out_onnx
    write_atomic(stem + ".decode.json", (json.dumps(decode, indent=1) + "\n").encode())
    return 0


if __name__ == "__main__":
    sys.exit(main())
