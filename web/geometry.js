// Geometry of the page: obstacle outlines (static and moving), robot poses, distances.
// Plain functions, loaded by the page and by node (tests/browser/geometry.test.mjs).
(function (root) {
  'use strict';

  /// The obstacle's file polygon: its "polygon", or its "rect" [x, y, w, h] as 4 vertices.
  function obstaclePolygon(o) {
    if (o.polygon) return o.polygon.map((p) => [p[0], p[1]]);
    const [x, y, w, h] = o.rect;
    return [[x, y], [x + w, y], [x + w, y + h], [x, y + h]];
  }

  /// Area centroid of a simple polygon (the vertex mean when its area is 0).
  function areaCentroid(poly) {
    let a = 0, cx = 0, cy = 0;
    for (let i = 0; i < poly.length; i++) {
      const [x0, y0] = poly[i], [x1, y1] = poly[(i + 1) % poly.length];
      const c = x0 * y1 - x1 * y0;
      a += c; cx += (x0 + x1) * c; cy += (y0 + y1) * c;
    }
    if (Math.abs(a) < 1e-300) {
      const n = poly.length;
      return [poly.reduce((s, p) => s + p[0], 0) / n, poly.reduce((s, p) => s + p[1], 0) / n];
    }
    return [cx / (3 * a), cy / (3 * a)];
  }

  /// The keyframe-table time that world time t plays (the scenario format's `repeat`:
  /// once holds the last pose, loop starts again, ping-pong plays backwards and forwards).
  function localTime(keys, repeat, t) {
    if (!(t > 0)) return 0;
    const d = keys[keys.length - 1][0];
    if (keys.length < 2 || !(d > 0) || !repeat || repeat === 'once') return Math.min(t, d);
    const p = repeat === 'ping-pong' ? 2 * d : d;
    let u = t % p;
    if (repeat === 'ping-pong' && u > d) u = p - u;
    return u;
  }

  /// [dx, dy, dtheta] of a motion at world time t, linear between keyframes.
  function displacementAt(motion, t) {
    let keys = motion.keyframes.map((k) => [k[0], k[1] || 0, k[2] || 0, k[3] || 0]);
    if (keys.length === 0) return [0, 0, 0];
    if (keys[0][0] > 0) keys = [[0, 0, 0, 0]].concat(keys);
    if (keys.length === 1) return keys[0].slice(1);
    const u = localTime(keys, motion.repeat, t);
    let i = 0;
    while (i < keys.length - 2 && keys[i + 1][0] <= u) i++;
    const a = keys[i], b = keys[i + 1];
    if (u >= b[0]) return b.slice(1);
    const f = (u - a[0]) / (b[0] - a[0]);
    return [a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2]), a[3] + f * (b[3] - a[3])];
  }

  /// The outline of an obstacle at time t (s): its file polygon rotated by dtheta(t) about
  /// the motion's pivot (default: the polygon's area centroid), then translated by
  /// (dx(t), dy(t)). A static obstacle is its file polygon at every time.
  function obstaclePolygonAt(obstacle, t) {
    const poly = obstaclePolygon(obstacle);
    const motion = obstacle.motion;
    if (!motion || !motion.keyframes || motion.keyframes.length === 0) return poly;
    const [dx, dy, dth] = displacementAt(motion, t);
    const pivot = motion.pivot || areaCentroid(poly);
    const c = Math.cos(dth), s = Math.sin(dth);
    return poly.map(([x, y]) => {
      const rx = x - pivot[0], ry = y - pivot[1];
      return [c * rx - s * ry + pivot[0] + dx, s * rx + c * ry + pivot[1] + dy];
    });
  }

  /// The robot polygon placed at pose [x, y, theta].
  function placeRobot(robot, pose) {
    const c = Math.cos(pose[2] || 0), s = Math.sin(pose[2] || 0);
    return robot.map(([x, y]) => [c * x - s * y + pose[0], s * x + c * y + pose[1]]);
  }

  function segmentPointDistance(a, b, p) {
    const vx = b[0] - a[0], vy = b[1] - a[1];
    const l2 = vx * vx + vy * vy;
    let f = l2 > 0 ? ((p[0] - a[0]) * vx + (p[1] - a[1]) * vy) / l2 : 0;
    f = Math.max(0, Math.min(1, f));
    return Math.hypot(a[0] + f * vx - p[0], a[1] + f * vy - p[1]);
  }

  function pointInPolygon(p, poly) {
    let inside = false;
    for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
      const [xi, yi] = poly[i], [xj, yj] = poly[j];
      if ((yi > p[1]) !== (yj > p[1]) && p[0] < ((xj - xi) * (p[1] - yi)) / (yj - yi) + xi) inside = !inside;
    }
    return inside;
  }

  /// Distance between two polygons (0 when they overlap), from their vertices and edges.
  function polygonDistance(a, b) {
    if (pointInPolygon(a[0], b) || pointInPolygon(b[0], a)) return 0;
    let d = Infinity;
    for (const [p, q] of [[a, b], [b, a]]) {
      for (const v of p) {
        for (let i = 0; i < q.length; i++) d = Math.min(d, segmentPointDistance(q[i], q[(i + 1) % q.length], v));
      }
    }
    return d;
  }

  root.freewayGeometry = { obstaclePolygon, obstaclePolygonAt, areaCentroid, placeRobot, polygonDistance,
    pointInPolygon, segmentPointDistance };
  if (typeof module !== 'undefined') module.exports = root.freewayGeometry;
})(typeof window !== 'undefined' ? window : globalThis);
