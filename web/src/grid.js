// The 2D grid: every unit as the outline of its nodes seen from above (hexagons for octahedra,
// triangles for tetrahedra, half hexagons for pentahedra), installed pieces filled.
const SVG = 'http://www.w3.org/2000/svg';
const SHRINK = 0.5;

function hull(points) {
  const p = [...points].sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  if (p.length < 3) return p;
  const cross = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  const lower = [];
  for (const q of p) {
    while (lower.length >= 2 && cross(lower[lower.length - 2], lower[lower.length - 1], q) <= 1e-12) lower.pop();
    lower.push(q);
  }
  const upper = [];
  for (const q of p.reverse()) {
    while (upper.length >= 2 && cross(upper[upper.length - 2], upper[upper.length - 1], q) <= 1e-12) upper.pop();
    upper.push(q);
  }
  return lower.slice(0, -1).concat(upper.slice(0, -1));
}

export class Grid {
  constructor(svg, structure) {
    this.svg = svg;
    this.structure = structure;
    // As in docs/model.md section 1 (and `trussplan draw`): the truss's X axis (line i) points down,
    // its Y axis (column j) right.
    this.xy = structure.nodes.map((n) => [n.xyz[1], n.xyz[0]]);
    const xs = this.xy.map((p) => p[0]);
    const ys = this.xy.map((p) => p[1]);
    const margin = 0.1 * Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys), 1e-6);
    const x0 = Math.min(...xs) - margin;
    const y0 = Math.min(...ys) - margin;
    const w = Math.max(...xs) - x0 + margin;
    const h = Math.max(...ys) - y0 + margin;
    this.scale = Math.max(w, h);
    // Labels and strokes are sized for a truss about one unit across.
    svg.setAttribute('viewBox', `${x0 / this.scale} ${y0 / this.scale} ${w / this.scale} ${h / this.scale}`);
    this.pieceLayer = document.createElementNS(SVG, 'g');
    const unitLayer = document.createElementNS(SVG, 'g');
    const labelLayer = document.createElementNS(SVG, 'g');
    svg.replaceChildren(this.pieceLayer, unitLayer, labelLayer);
    // Sizes follow the strut length, so that the grid reads the same for any truss.
    const s0 = structure.struts[0];
    const strut = s0 ? Math.hypot(this.xy[s0.a][0] - this.xy[s0.b][0], this.xy[s0.a][1] - this.xy[s0.b][1]) / this.scale : 0.1;
    svg.style.setProperty('--stroke', (0.02 * strut).toFixed(5));
    for (const unit of structure.units) {
      // Seen from above, neighbouring units overlap: each is drawn at half its size.
      const poly = this.polygon(unit.nodes, SHRINK, this.centroid(unit.nodes));
      poly.setAttribute('class', `unit ${unit.kind}`);
      poly.dataset.unit = unit.id;
      unitLayer.appendChild(poly);
      const [cx, cy] = this.centroid(unit.nodes);
      const text = document.createElementNS(SVG, 'text');
      text.setAttribute('x', cx);
      text.setAttribute('y', cy);
      text.setAttribute('font-size', (0.07 * strut).toFixed(5));
      text.textContent = unit.label;
      labelLayer.appendChild(text);
    }
  }

  centroid(nodes) {
    let x = 0;
    let y = 0;
    for (const n of nodes) {
      x += this.xy[n][0];
      y += this.xy[n][1];
    }
    return [x / nodes.length / this.scale, y / nodes.length / this.scale];
  }

  polygon(nodes, shrink, [cx, cy]) {
    const points = hull(nodes.map((n) => [this.xy[n][0] / this.scale, this.xy[n][1] / this.scale]))
      .map(([x, y]) => `${(cx + (x - cx) * shrink).toFixed(5)},${(cy + (y - cy) * shrink).toFixed(5)}`);
    const poly = document.createElementNS(SVG, 'polygon');
    poly.setAttribute('points', points.join(' '));
    return poly;
  }

  /// Fills the pieces that `tasks` leave installed; the last task's in orange.
  show(tasks) {
    const installed = new Map();
    for (const t of tasks) {
      if (t.action === 'remove') installed.delete(t.piece);
      else installed.set(t.piece, t);
    }
    const last = tasks.length ? tasks[tasks.length - 1].piece : -1;
    this.pieceLayer.replaceChildren();
    for (const id of installed.keys()) {
      const piece = this.structure.pieces[id];
      const unit = this.structure.units[piece.unit];
      const poly = this.polygon(piece.nodes, SHRINK * 0.92, this.centroid(unit.nodes));
      poly.setAttribute('class', `piece ${piece.kind.replace(' ', '-')}${id === last ? ' current' : ''}`);
      poly.dataset.piece = id;
      const title = document.createElementNS(SVG, 'title');
      title.textContent = piece.label;
      poly.appendChild(title);
      this.pieceLayer.appendChild(poly);
    }
    return installed.size;
  }
}
