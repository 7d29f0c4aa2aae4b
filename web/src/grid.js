// The 2D grid: every unit as the outline of its nodes seen from above (hexagons for octahedra,
// triangles for tetrahedra, half hexagons for pentahedra), installed pieces filled.
const SVG = 'http://www.w3.org/2000/svg';
const SHRINK = 0.5;
// The clock rose's ring radius and the band it takes under the truss, in the drawing's units (the
// truss is about one across).
const ROSE_RADIUS = 0.035;
const ROSE_BAND = 0.13;

/// The unit direction on the page of clock hour `clock`. The model's hour h heads 30h degrees
/// from +X toward +Y (core/cell.hpp), and the grid shows X down and Y right: 12 points down, 3
/// right, 6 up, 9 left, so the hours run counter-clockwise, as in `trussplan draw`.
export function hourDirection(clock) {
  const a = (clock * Math.PI) / 6;
  return [Math.sin(a), Math.cos(a)];
}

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

function element(name, attributes) {
  const e = document.createElementNS(SVG, name);
  for (const [k, v] of Object.entries(attributes)) e.setAttribute(k, v);
  return e;
}

/// The clock rose at (cx, cy): a ring with ticks at the six approach hours, hours 12, 3, 6 and 9
/// written where they lie, an arrow from 12 toward 3 for the way they run, and a caption.
function clockRose(cx, cy) {
  const at = (clock, radius) => {
    const [dx, dy] = hourDirection(clock);
    return [cx + radius * dx, cy + radius * dy];
  };
  const rose = element('g', { id: 'clock-rose' });
  rose.appendChild(element('title', {})).textContent = 'clock hours on the grid: 12 down, counter-clockwise';
  rose.appendChild(element('circle', { class: 'ring', cx, cy, r: ROSE_RADIUS }));
  for (let clock = 2; clock <= 12; clock += 2) {
    const [a, b] = [at(clock, 0.75 * ROSE_RADIUS), at(clock, ROSE_RADIUS)];
    rose.appendChild(element('line', { class: 'tick', x1: a[0], y1: a[1], x2: b[0], y2: b[1] }));
  }
  for (const clock of [12, 3, 6, 9]) {
    const [x, y] = at(clock, 1.6 * ROSE_RADIUS);
    rose.appendChild(element('text', { class: 'hour', 'data-hour': clock, x, y })).textContent = String(clock);
  }
  const r = 0.55 * ROSE_RADIUS;
  const [sx, sy] = at(0.6, r);
  const [ex, ey] = at(2.4, r);
  // From near 12 (down) toward 3 (right) is counter-clockwise on the page, y down: sweep flag 0.
  rose.appendChild(element('path', { class: 'running', d: `M ${sx} ${sy} A ${r} ${r} 0 0 0 ${ex} ${ey}` }));
  const [tx, ty] = at(3, r);
  const [nx, ny] = [tx - ex, ty - ey];
  rose.appendChild(element('polygon', {
    class: 'running',
    points: [[tx, ty], [ex - 0.6 * ny, ey + 0.6 * nx], [ex + 0.6 * ny, ey - 0.6 * nx]].map((p) => p.join(',')).join(' '),
  }));
  const caption = element('text', { class: 'caption', x: cx - 2.7 * ROSE_RADIUS, y: cy });
  caption.textContent = 'clock hours';
  rose.appendChild(caption);
  return rose;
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
    // A band under the truss holds the clock rose, so that it covers no unit.
    svg.setAttribute('viewBox', `${x0 / this.scale} ${y0 / this.scale} ${w / this.scale} ${h / this.scale + ROSE_BAND}`);
    this.pieceLayer = document.createElementNS(SVG, 'g');
    const unitLayer = document.createElementNS(SVG, 'g');
    const labelLayer = document.createElementNS(SVG, 'g');
    svg.replaceChildren(this.pieceLayer, unitLayer, labelLayer,
      clockRose((x0 + w) / this.scale - ROSE_RADIUS - 0.03, (y0 + h) / this.scale + ROSE_BAND / 2));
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
