// The explain panel: `luxel explain --json`'s document for one pixel as
// the lecture's terms. Every number cell keeps its full value in
// data-value (what web/tests compares with the command line).

const fmt = (v) => (typeof v === 'number' ? (Number.isInteger(v) ? String(v) : v.toFixed(4)) : String(v));

function cell(tr, value, key) {
  const td = document.createElement('td');
  if (Array.isArray(value)) {
    td.textContent = `(${value.map(fmt).join(', ')})`;
    td.dataset.value = JSON.stringify(value);
  } else if (value === null || value === undefined) {
    td.textContent = '—';
  } else {
    td.textContent = fmt(value);
    td.dataset.value = JSON.stringify(value);
  }
  if (key) td.dataset.key = key;
  tr.append(td);
}

function table(rows, key) {
  const t = document.createElement('table');
  for (const [label, value, path] of rows) {
    const tr = document.createElement('tr');
    const th = document.createElement('th');
    th.textContent = label;
    tr.append(th);
    cell(tr, value, `${key}${path}`);
    t.append(tr);
  }
  return t;
}

export function showExplanation(panel, e) {
  const h = document.createElement('h2');
  h.textContent = `Pixel (${e.pixel[0]}, ${e.pixel[1]}) — ${e.integrator}`;
  const parts = [h];
  const p = (text) => Object.assign(document.createElement('p'), { textContent: text, className: 'note' });
  if (e.background) {
    parts.push(p('The ray escapes: the background and environment.'), table([['total', e.total, 'total']], ''));
  } else {
    const m = e.material;
    parts.push(p(`${e.object.name} (${e.object.type}), material ${m.name}: ka ${fmt(m.ambient[0])}…, kd, ks, α = ${m.shininess}, ${m.specular_model}`));
    parts.push(table([
      ['t', e.t, 't'], ['p', e.p, 'p'], ['n', e.n, 'n'], ['v', e.v, 'v'],
      ['Ia', e.ambient.Ia, 'ambient.Ia'], ['ka·Ia', e.ambient.term, 'ambient.term'],
    ], ''));
    e.lights.forEach((l, i) => {
      parts.push(p(`light ${l.index}: ${l.name} (${l.type})${l.blocked_by ? `, blocked by ${l.blocked_by.name}` : ''}`));
      const lobe = 'v_dot_r' in l ? [['r', l.r, 'r'], ['v·r', l.v_dot_r, 'v_dot_r']] : [['h', l.h, 'h'], ['n·h', l.n_dot_h, 'n_dot_h']];
      parts.push(table([
        ['l', l.l, 'l'], ['distance', l.distance, 'distance'], ['falloff', l.falloff, 'falloff'], ['cone', l.cone, 'cone'], ['I', l.I, 'I'],
        ['n·l', l.n_dot_l, 'n_dot_l'], ...lobe, ['(·)^α', l.specular_factor, 'specular_factor'],
        ['kd·I·n·l', l.diffuse, 'diffuse'], ['ks·I·(·)^α', l.specular, 'specular'],
      ], `lights.${i}.`));
    });
    parts.push(table([['total', e.total, 'total']], ''));
  }
  for (const note of e.notes ?? []) parts.push(p(note));
  panel.replaceChildren(...parts);
  panel.dataset.pixel = e.pixel.join(',');
}
