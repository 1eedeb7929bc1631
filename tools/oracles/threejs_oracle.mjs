// three.js (npm `three`, r187) as an oracle for Penumbra's exports, run under node:
//   light-probe DIR   LightProbeGenerator.fromCubeTexture on DIR/{px,nx,py,ny,pz,nz}.hdr, decoded
//                     by three.js's HDRLoader (FloatType); prints {"coefficients": 9 x [r, g, b]}
//   irradiance FILE   reads {"coefficients": 9 x [r, g, b], "directions": [[x, y, z], ...]} from
//                     FILE; prints {"irradiance": [...], "radiance": [...]} from a LightProbe's
//                     SphericalHarmonics3 getIrradianceAt / getAt at each direction
//   gltf FILE.glb     GLTFLoader.parse; prints every mesh: name, userData, world matrix, index
//                     array and every attribute (three.js lower-cases application-specific names)
// The three.js install is found through PENUMBRA_NODE_MODULES (build.sh installs it under
// build/node/node_modules). Exit 0 on success, 2 on bad arguments or unreadable input.
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

function fail(message) {
  process.stderr.write(`threejs_oracle: ${message}\n`);
  process.exit(2);
}

const modules = process.env.PENUMBRA_NODE_MODULES;
if (!modules || !fs.existsSync(path.join(modules, 'three', 'package.json')))
  fail('set PENUMBRA_NODE_MODULES to a node_modules directory holding three');
// Every module is imported by file URL from that one directory, so LightProbeGenerator's own
// `import 'three'` resolves to the same three.module.js instance.
const load = (relative) => import(pathToFileURL(path.join(modules, 'three', relative)).href);
const THREE = await load('build/three.module.js');

function readArrayBuffer(file) {
  let bytes;
  try {
    bytes = fs.readFileSync(file);
  } catch (e) {
    fail(`cannot read ${file}: ${e.message}`);
  }
  return bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
}

// fromCubeTexture draws each face into a 2D canvas and reads its pixels back as bytes / 255. Under
// node there is no canvas: this one hands back the decoded float texels times 255, so the
// generator sees the HDR values themselves (no 8-bit rounding) and its own code does the rest.
function installCanvasShim() {
  globalThis.document = {
    createElement(tag) {
      if (tag !== 'canvas') fail(`unexpected document.createElement('${tag}')`);
      let image = null;
      return {
        width: 0,
        height: 0,
        getContext() {
          return {
            drawImage(img) {
              image = img;
            },
            getImageData() {
              const data = new Float64Array(image.data.length);
              for (let i = 0; i < data.length; i++) data[i] = image.data[i] * 255;
              return { data, width: image.width, height: image.height };
            },
          };
        },
      };
    },
  };
}

async function lightProbe(dir) {
  const { HDRLoader } = await load('examples/jsm/loaders/HDRLoader.js');
  const { LightProbeGenerator } = await load('examples/jsm/lights/LightProbeGenerator.js');
  const loader = new HDRLoader().setDataType(THREE.FloatType);
  // CubeTexture image order is three.js's face order px, nx, py, ny, pz, nz.
  const faces = ['px', 'nx', 'py', 'ny', 'pz', 'nz'].map((f) => {
    const t = loader.parse(readArrayBuffer(path.join(dir, `${f}.hdr`)));
    return { width: t.width, height: t.height, data: t.data };
  });
  const cube = new THREE.CubeTexture(faces);
  cube.colorSpace = THREE.LinearSRGBColorSpace;
  installCanvasShim();
  const probe = LightProbeGenerator.fromCubeTexture(cube);
  return { coefficients: probe.sh.coefficients.map((v) => [v.x, v.y, v.z]) };
}

function irradiance(input) {
  const sh = new THREE.SphericalHarmonics3().fromArray(input.coefficients.flat());
  const probe = new THREE.LightProbe(sh);
  const out = { irradiance: [], radiance: [] };
  const target = new THREE.Vector3();
  for (const d of input.directions) {
    const n = new THREE.Vector3(d[0], d[1], d[2]).normalize();
    probe.sh.getIrradianceAt(n, target);
    out.irradiance.push([target.x, target.y, target.z]);
    probe.sh.getAt(n, target);
    out.radiance.push([target.x, target.y, target.z]);
  }
  return out;
}

async function gltf(file) {
  const { GLTFLoader } = await load('examples/jsm/loaders/GLTFLoader.js');
  const data = readArrayBuffer(file);
  const result = await new Promise((resolve, reject) =>
    new GLTFLoader().parse(data, '', resolve, reject),
  ).catch((e) => fail(`GLTFLoader: ${e && e.message ? e.message : e}`));
  result.scene.updateMatrixWorld(true);
  const meshes = [];
  result.scene.traverse((o) => {
    if (!o.isMesh) return;
    const attributes = {};
    for (const [name, a] of Object.entries(o.geometry.attributes))
      attributes[name] = { itemSize: a.itemSize, normalized: a.normalized, array: Array.from(a.array) };
    meshes.push({
      name: o.name,
      userData: o.userData,
      matrixWorld: Array.from(o.matrixWorld.elements),
      index: o.geometry.index ? Array.from(o.geometry.index.array) : null,
      attributes,
    });
  });
  return { meshes };
}

const [command, arg] = process.argv.slice(2);
let out;
if (command === 'light-probe' && arg) out = await lightProbe(arg);
else if (command === 'irradiance' && arg) {
  let input;
  try {
    input = JSON.parse(Buffer.from(readArrayBuffer(arg)).toString('utf8'));
  } catch (e) {
    fail(`${arg}: ${e.message}`);
  }
  out = irradiance(input);
}
else if (command === 'gltf' && arg) out = await gltf(arg);
else fail('usage: threejs_oracle.mjs light-probe DIR | irradiance FILE.json | gltf FILE.glb');
process.stdout.write(JSON.stringify(out) + '\n');
