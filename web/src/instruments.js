// The attitude indicator (artificial horizon: the horizon turns by the roll and moves
// by the pitch, the board's symbol stays) and the compass rose (the card turns so that
// the heading is under the lubber line at the top; the truth, when known, in orange).
const RAD = Math.PI / 180;

/** A triangle pointing outward at `radius` from the centre, turned by `degrees` (clockwise). */
function pointer(g, degrees, radius, color) {
  g.save();
  g.rotate(degrees * RAD);
  g.fillStyle = color;
  g.beginPath();
  g.moveTo(0, -radius);
  g.lineTo(-7, -radius + 12);
  g.lineTo(7, -radius + 12);
  g.closePath();
  g.fill();
  g.restore();
}

export function drawAttitude(canvas, roll, pitch) {
  const g = canvas.getContext("2d");
  const w = canvas.width, h = canvas.height, r = Math.min(w, h) / 2 - 6;
  g.clearRect(0, 0, w, h);
  g.save();
  g.translate(w / 2, h / 2);
  g.beginPath();
  g.arc(0, 0, r, 0, 2 * Math.PI);
  g.clip();
  // ZYX angles of the body frame (X nose, Y left, Z up): roll > 0 is the right side
  // down (the horizon turns anticlockwise), pitch > 0 the nose down (the horizon rises).
  const scale = r / 45; // pixels per degree of pitch
  g.save();
  g.rotate(-(roll || 0) * RAD);
  g.translate(0, -(pitch || 0) * scale);
  g.fillStyle = "#3b82c4";
  g.fillRect(-2 * r, -4 * r, 4 * r, 4 * r);
  g.fillStyle = "#8a5a2b";
  g.fillRect(-2 * r, 0, 4 * r, 4 * r);
  g.strokeStyle = "#fff";
  g.fillStyle = "#fff";
  g.lineWidth = 2;
  g.beginPath();
  g.moveTo(-2 * r, 0);
  g.lineTo(2 * r, 0);
  g.stroke();
  g.font = "11px sans-serif";
  g.lineWidth = 1;
  for (let p = -80; p <= 80; p += 10) {
    if (p === 0) continue;
    const y = -p * scale, half = p % 20 === 0 ? r * 0.3 : r * 0.15;
    g.beginPath();
    g.moveTo(-half, y);
    g.lineTo(half, y);
    g.stroke();
    if (p % 20 === 0) g.fillText(String(Math.abs(p)), half + 4, y + 4);
  }
  g.restore();
  // roll scale and pointer
  g.strokeStyle = "#fff";
  g.lineWidth = 2;
  for (const a of [-60, -45, -30, -20, -10, 0, 10, 20, 30, 45, 60]) {
    const t = (a - 90) * RAD, inner = a % 30 === 0 ? r - 14 : r - 8;
    g.beginPath();
    g.moveTo(Math.cos(t) * inner, Math.sin(t) * inner);
    g.lineTo(Math.cos(t) * r, Math.sin(t) * r);
    g.stroke();
  }
  pointer(g, -(roll || 0), r - 16, "#ffeb3b");
  // the board's symbol
  g.strokeStyle = "#ffeb3b";
  g.lineWidth = 4;
  g.beginPath();
  g.moveTo(-r * 0.5, 0);
  g.lineTo(-r * 0.15, 0);
  g.lineTo(0, r * 0.1);
  g.lineTo(r * 0.15, 0);
  g.lineTo(r * 0.5, 0);
  g.stroke();
  g.restore();
  g.strokeStyle = "#607080";
  g.lineWidth = 3;
  g.beginPath();
  g.arc(w / 2, h / 2, r, 0, 2 * Math.PI);
  g.stroke();
}

export function drawCompass(canvas, heading, truth) {
  const g = canvas.getContext("2d");
  const w = canvas.width, h = canvas.height, r = Math.min(w, h) / 2 - 6;
  g.clearRect(0, 0, w, h);
  g.save();
  g.translate(w / 2, h / 2);
  g.fillStyle = "#0f1318";
  g.beginPath();
  g.arc(0, 0, r, 0, 2 * Math.PI);
  g.fill();
  const card = heading == null ? 0 : heading;
  g.save();
  g.rotate(-card * RAD);
  g.strokeStyle = "#cfd8dc";
  g.fillStyle = "#cfd8dc";
  g.textAlign = "center";
  g.textBaseline = "middle";
  for (let d = 0; d < 360; d += 5) {
    const major = d % 30 === 0, len = major ? 14 : d % 10 === 0 ? 9 : 5;
    g.lineWidth = major ? 2 : 1;
    g.save();
    g.rotate(d * RAD);
    g.beginPath();
    g.moveTo(0, -r);
    g.lineTo(0, -r + len);
    g.stroke();
    if (major) {
      const names = { 0: "N", 90: "E", 180: "S", 270: "W" };
      g.font = names[d] ? "bold 18px sans-serif" : "12px sans-serif";
      g.fillStyle = d === 0 ? "#ef5350" : "#cfd8dc";
      g.fillText(names[d] || String(d / 10), 0, -r + 28);
    }
    g.restore();
  }
  if (truth != null) pointer(g, truth, r - 40, "#ffb74d");
  g.restore();
  // lubber line and the board's outline, fixed
  g.fillStyle = "#ffeb3b";
  g.beginPath();
  g.moveTo(0, -r - 2);
  g.lineTo(-8, -r + 12);
  g.lineTo(8, -r + 12);
  g.closePath();
  g.fill();
  g.strokeStyle = "#ffeb3b";
  g.lineWidth = 2;
  g.strokeRect(-14, -20, 28, 40);
  g.beginPath();
  g.moveTo(0, -20);
  g.lineTo(0, -34);
  g.stroke();
  g.font = "bold 20px sans-serif";
  g.fillStyle = "#fff";
  g.textAlign = "center";
  g.fillText(heading == null ? "–" : heading.toFixed(0) + "°", 0, 5);
  g.restore();
}
