// Runs the original MoveNet TensorFlow.js graph model (TensorFlow.js 4.22,
// wasm backend, no tfjs-node) on crops, the reference for
// tests/cue/movenet_parity_test.cc.
//
// node tools/movenet/reference.mjs --modules DIR --model MODEL.json --out OUT.json CROP.rgb...
//   DIR        a node_modules folder holding @tensorflow/tfjs-core, -converter
//              and -backend-wasm 4.22 (scripts/setup_models.sh installs them)
//   MODEL.json the tfjs graph model (its .bin beside it)
//   CROP.rgb   S*S*3 bytes, RGB, row-major: the detector's own input crop
// OUT.json: [{ "input": CROP, "keypoints": [[y, x, score] x17] (the graph's own
//   decoded output, normalised), "heatmaps"|"centre"|"regression"|"offsets":
//   { "shape": [1, C, H, W], "data": [...] } (NCHW, as the ONNX heads) }, ...]
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';

function fail(message) {
  process.stderr.write(`reference.mjs: ${message}\n`);
  process.exit(1);
}

const args = process.argv.slice(2);
const options = { crops: [] };
for (let i = 0; i < args.length; ++i) {
  if (args[i] === '--modules' || args[i] === '--model' || args[i] === '--out') {
    if (i + 1 >= args.length) fail(`${args[i]} needs a value`);
    options[args[i].slice(2)] = args[++i];
  } else {
    options.crops.push(args[i]);
  }
}
if (!options.modules || !options.model || !options.out || options.crops.length === 0) {
  fail('usage: --modules DIR --model MODEL.json --out OUT.json CROP.rgb...');
}

const require = createRequire(path.join(path.resolve(options.modules), 'index.js'));
let tf;
let wasm;
try {
  tf = require('@tensorflow/tfjs-core');
  require('@tensorflow/tfjs-converter');
  wasm = require('@tensorflow/tfjs-backend-wasm');
} catch (e) {
  fail(`cannot load TensorFlow.js from ${options.modules} (run scripts/setup_models.sh): ${e.message}`);
}
const converter = require('@tensorflow/tfjs-converter');

if (tf.version_core !== '4.22.0') fail(`tfjs-core ${tf.version_core}, expected 4.22.0`);
wasm.setThreadsCount?.(1);
await tf.setBackend('wasm');
await tf.ready();

const model = JSON.parse(fs.readFileSync(options.model, 'utf8'));
const dir = path.dirname(options.model);
const weightSpecs = [];
const buffers = [];
for (const group of model.weightsManifest) {
  weightSpecs.push(...group.weights);
  for (const p of group.paths) buffers.push(fs.readFileSync(path.join(dir, p)));
}
const all = Buffer.concat(buffers);
const weightData = all.buffer.slice(all.byteOffset, all.byteOffset + all.byteLength);
const graph = await converter.loadGraphModel(
    tf.io.fromMemory({ modelTopology: model.modelTopology, weightSpecs, weightData, format: model.format }));

const inputDims = model.signature.inputs['input:0'].tensorShape.dim.map((d) => Number(d.size));
const size = inputDims[1];
const P = 'StatefulPartitionedCall/';
// The graph's own names for the four heads (as tools/movenet/tfjs_to_onnx.py cuts them).
const nodeInput = (name) => {
  const node = model.modelTopology.node.find((n) => n.name === name);
  if (!node) fail(`graph has no node ${name}`);
  return node.input[0];
};
const heads = {
  heatmaps: `${P}Sigmoid`,
  centre: `${P}Sigmoid_1`,
  regression: nodeInput(`${P}GatherNd`),
  offsets: nodeInput(`${P}GatherNd_1`),
};
const names = ['Identity', ...Object.values(heads)];

const results = [];
for (const crop of options.crops) {
  const bytes = fs.readFileSync(crop);
  if (bytes.length !== size * size * 3) fail(`${crop}: ${bytes.length} bytes, expected ${size}x${size}x3`);
  const input = tf.tensor4d(Int32Array.from(bytes), [1, size, size, 3], 'int32');
  const outputs = graph.execute(input, names);
  const result = { input: crop };
  const keypoints = outputs[0].arraySync()[0][0];
  result.keypoints = keypoints;
  Object.keys(heads).forEach((key, i) => {
    const nchw = tf.transpose(outputs[i + 1], [0, 3, 1, 2]);
    result[key] = { shape: nchw.shape, data: Array.from(nchw.dataSync()) };
    nchw.dispose();
  });
  outputs.forEach((t) => t.dispose());
  input.dispose();
  results.push(result);
}
fs.writeFileSync(options.out + '.tmp', JSON.stringify(results));
fs.renameSync(options.out + '.tmp', options.out);
