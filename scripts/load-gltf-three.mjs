#!/usr/bin/env node
// Loads a GLB with three.js's GLTFLoader (as a web page would), plays its animation to the
// end, and prints one JSON object: the objects three.js built (type, name, vertex count,
// morph target count), the animation clip (duration, tracks) and the ball's final position.
//
//   node scripts/load-gltf-three.mjs FILE.glb [X,Y,Z ...]
//
// With points, it also prints where the file's first camera puts each of them, in normalised
// device coordinates (x right, y up, both -1..1 across the picture).
//
// three.js is looked up in .ci/node_modules (`npm ci --prefix .ci` installs it). Exit status 1
// when three.js cannot load the file, 2 when three.js or the file is missing.
import { readFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const base = join(here, "..", ".ci", "node_modules", "three");
let THREE, GLTFLoader;
try {
  THREE = await import(pathToFileURL(join(base, "build", "three.module.js")).href);
  ({ GLTFLoader } = await import(pathToFileURL(join(base, "examples", "jsm", "loaders", "GLTFLoader.js")).href));
} catch (e) {
  console.error(`load-gltf-three: three.js is not installed in .ci/node_modules (npm ci --prefix .ci): ${e.message}`);
  process.exit(2);
}
const file = process.argv[2];
const points = process.argv.slice(3).map((p) => p.split(",").map(Number));
if (!file) {
  console.error("usage: node scripts/load-gltf-three.mjs FILE.glb");
  process.exit(2);
}
let buf;
try {
  buf = readFileSync(file);
} catch (e) {
  console.error(`load-gltf-three: cannot read ${file}: ${e.message}`);
  process.exit(2);
}
const ab = buf.buffer.slice(buf.byteOffset, buf.byteOffset + buf.byteLength);
new GLTFLoader().parse(
  ab,
  "",
  (gltf) => {
    const objects = [];
    gltf.scene.traverse((o) => {
      if (o.isMesh || o.isLine || o.isPoints) {
        const g = o.geometry;
        objects.push({
          type: o.type,
          name: o.name,
          vertices: g.attributes.position.count,
          morphTargets: (g.morphAttributes.position || []).length,
        });
      }
    });
    const clip = gltf.animations[0];
    let ball = null;
    if (clip) {
      const mixer = new THREE.AnimationMixer(gltf.scene);
      const action = mixer.clipAction(clip);
      action.setLoop(THREE.LoopOnce);
      action.clampWhenFinished = true;
      action.play();
      mixer.setTime(clip.duration);
    }
    const b = gltf.scene.getObjectByName("ball");
    if (b) ball = b.position.toArray();
    let projected = null;
    if (gltf.cameras.length > 0 && points.length > 0) {
      const cam = gltf.cameras[0];
      gltf.scene.updateMatrixWorld(true);
      cam.updateMatrixWorld(true);
      projected = points.map((p) => new THREE.Vector3(...p).project(cam).toArray().slice(0, 2));
    }
    console.log(
      JSON.stringify({
        objects,
        animation: clip ? { duration: clip.duration, tracks: clip.tracks.map((t) => ({ name: t.name, keys: t.times.length })) } : null,
        ballEnd: ball,
        cameras: gltf.cameras.length,
        projected,
      }),
    );
  },
  (e) => {
    console.error(`three.js could not load ${file}: ${e.message ?? e}`);
    process.exit(1);
  },
);
