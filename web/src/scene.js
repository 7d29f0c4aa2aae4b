// The 3D view: every strut of the truss as a faint line, the installed ones as cylinders, the
// current piece's in orange, nodes as spheres once a strut reaches them.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const STRUT = new THREE.MeshStandardMaterial({ color: 0x5b7a99, metalness: 0.3, roughness: 0.5 });
const CURRENT = new THREE.MeshStandardMaterial({ color: 0xf0a030, metalness: 0.2, roughness: 0.5 });
const NODE = new THREE.MeshStandardMaterial({ color: 0x34495e, metalness: 0.4, roughness: 0.4 });

export class TrussScene {
  constructor(container, structure) {
    this.structure = structure;
    this.container = container;
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0xffffff);
    this.points = structure.nodes.map((n) => new THREE.Vector3(n.xyz[0], n.xyz[1], n.xyz[2]));
    const box = new THREE.Box3().setFromPoints(this.points);
    this.center = box.getCenter(new THREE.Vector3());
    const size = box.getSize(new THREE.Vector3()).length() || 1;
    const strutLength = structure.struts.length
      ? this.points[structure.struts[0].a].distanceTo(this.points[structure.struts[0].b]) : 1;
    this.radius = strutLength * 0.025;
    this.strutGeometry = new THREE.CylinderGeometry(this.radius, this.radius, 1, 10);
    this.nodeGeometry = new THREE.SphereGeometry(this.radius * 2.2, 14, 10);

    // The whole truss, faint, so that the growth is seen against what is still to come.
    const outline = [];
    for (const s of structure.struts) outline.push(this.points[s.a], this.points[s.b]);
    const ghost = new THREE.LineSegments(
      new THREE.BufferGeometry().setFromPoints(outline),
      new THREE.LineBasicMaterial({ color: 0xc8d0d8 }));
    ghost.name = 'outline';
    this.scene.add(ghost);
    this.struts = new THREE.Group();
    this.struts.name = 'installed-struts';
    this.nodes = new THREE.Group();
    this.nodes.name = 'installed-nodes';
    this.scene.add(this.struts, this.nodes);
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.9));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(1, -1, 2);
    this.scene.add(sun);

    this.camera = new THREE.PerspectiveCamera(40, 1, size / 100, size * 20);
    // Z is up (the truss stands on its bottom layer); look from below-front and above.
    this.camera.up.set(0, 0, 1);
    this.camera.position.copy(this.center).add(new THREE.Vector3(0.1 * size, -1.1 * size, 0.9 * size));
    this.camera.lookAt(this.center);
    this.renderer = null;
    try {
      this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
      this.renderer.setPixelRatio(window.devicePixelRatio || 1);
      container.appendChild(this.renderer.domElement);
      this.controls = new OrbitControls(this.camera, this.renderer.domElement);
      this.controls.target.copy(this.center);
      this.controls.addEventListener('change', () => this.render());
      window.addEventListener('resize', () => this.resize());
      this.resize();
    } catch (e) {
      this.renderer = null;
      const message = container.querySelector('#webgl-message');
      if (message) {
        message.hidden = false;
        message.textContent = `No WebGL here (${e.message}): the 3D view is not drawn.`;
      }
    }
  }

  resize() {
    if (!this.renderer) return;
    const w = this.container.clientWidth || 400;
    const h = this.container.clientHeight || 300;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() {
    if (this.renderer) this.renderer.render(this.scene, this.camera);
  }

  /// Shows `struts` (ids in install order) installed; the last `current` of them in orange.
  show(struts, current) {
    for (const group of [this.struts, this.nodes]) group.clear();
    const nodes = new Set();
    const up = new THREE.Vector3(0, 1, 0);
    struts.forEach((id, k) => {
      const s = this.structure.struts[id];
      const a = this.points[s.a];
      const b = this.points[s.b];
      const mesh = new THREE.Mesh(this.strutGeometry, k >= struts.length - current ? CURRENT : STRUT);
      mesh.position.copy(a).add(b).multiplyScalar(0.5);
      mesh.scale.set(1, a.distanceTo(b), 1);
      mesh.quaternion.setFromUnitVectors(up, b.clone().sub(a).normalize());
      mesh.userData.strut = id;
      this.struts.add(mesh);
      nodes.add(s.a);
      nodes.add(s.b);
    });
    for (const n of nodes) {
      const sphere = new THREE.Mesh(this.nodeGeometry, NODE);
      sphere.position.copy(this.points[n]);
      this.nodes.add(sphere);
    }
    this.render();
    return this.struts.children.length;
  }

  /// The strut ids drawn installed, in scene order (for the tests).
  drawnStruts() {
    return this.struts.children.map((m) => m.userData.strut);
  }
}
