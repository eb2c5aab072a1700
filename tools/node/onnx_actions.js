// node onnx_actions.js MODEL OBS N DIM OUT: runs MODEL on N observations of DIM float32s (OBS,
// little-endian) with ONNX Runtime and writes the N x 2 float32 actions to OUT (tests only).
'use strict';
const fs = require('fs');
const ort = require('onnxruntime-node');

async function main() {
  const [model, obsFile, n, dim, out] = process.argv.slice(2);
  const N = Number(n), D = Number(dim);
  const buf = fs.readFileSync(obsFile);
  if (buf.length !== N * D * 4) throw new Error(`${obsFile}: ${buf.length} bytes, expected ${N * D * 4}`);
  const x = new Float32Array(buf.buffer, buf.byteOffset, N * D);
  const session = await ort.InferenceSession.create(model);
  const r = await session.run({ observation: new ort.Tensor('float32', Float32Array.from(x), [N, D]) });
  const a = r.action;
  if (a.dims.length !== 2 || a.dims[0] !== N || a.dims[1] !== 2) throw new Error(`action dims ${a.dims}`);
  fs.writeFileSync(out, Buffer.from(Float32Array.from(a.data).buffer));
  console.log(`ort ${ort.env.versions ? JSON.stringify(ort.env.versions) : ''}: ${N} actions`);
}

main().catch((e) => { console.error(e.message || e); process.exit(1); });
