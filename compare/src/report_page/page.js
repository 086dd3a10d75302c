// report.html's script (docs/report.md, "report.html"): plain JavaScript, no library, no network.
(function () {
  'use strict';
  var report = JSON.parse(document.getElementById('ffconform-report').textContent);
  var embeddedNode = document.getElementById('ffconform-images');
  var embedded = embeddedNode ? JSON.parse(embeddedNode.textContent) : null; // path -> data: URI
  var cases = report.cases;
  var byId = {};
  cases.forEach(function (c, i) { c._index = i; byId[c.id] = c; });

  function $(id) { return document.getElementById(id); }
  function esc(v) {
    return String(v).replace(/[&<>"']/g, function (ch) {
      return { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[ch];
    });
  }
  function num(v) { return v === null || v === undefined ? '' : String(v); }
  function fixed(v, d) { return v === null || v === undefined ? '' : Number(v).toFixed(d); }
  function imageUrl(path) { return embedded && embedded[path] ? embedded[path] : path; }
  function lightName(l) { return l === null ? '' : 'GL_LIGHT' + l; }
  function blameText(e) {
    var p = 100 * e.share;
    return (e.light === null ? '' : lightName(e.light) + ' ') + e.term + ' ' + (p > 0 && p < 0.5 ? '<1' : Math.round(p)) + '%';
  }

  // ---- pixels sidecars: images/<id>.pixels.js calls ffconformPixels ----
  var pixels = {}, waiting = {};
  function decodeSidecar(p) {
    var bin = atob(p.data), bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
    var view = new DataView(bytes.buffer), out = { width: p.width, height: p.height, view: view, bytes: bytes, sections: p.sections };
    return out;
  }
  window.ffconformPixels = function (p) {
    pixels[p.id] = decodeSidecar(p);
    (waiting[p.id] || []).forEach(function (f) { f(pixels[p.id]); });
    delete waiting[p.id];
  };
  function withPixels(c, done) {
    if (pixels[c.id]) return done(pixels[c.id]);
    var path = c.images && c.images.pixels;
    if (!path) return done(null);
    (waiting[c.id] = waiting[c.id] || []).push(done);
    if (embedded) return; // the embedded sidecars run after this script
    var s = document.createElement('script');
    s.src = path;
    s.onerror = function () { (waiting[c.id] || []).forEach(function (f) { f(null); }); delete waiting[c.id]; };
    document.body.appendChild(s);
  }
  // The values of pixel (x, y), y bottom-up (GL, as report.json), from a decoded sidecar.
  function valuesAt(px, x, y) {
    if (!px || x < 0 || y < 0 || x >= px.width || y >= px.height) return null;
    var i = y * px.width + x, v = { x: x, y: y };
    ['ref', 'test'].forEach(function (side) {
      var s = px.sections[side + '.rgba8'], f = px.sections[side + '.float'], cv = px.sections[side + '.coverage'];
      v[side] = {
        rgba8: s ? Array.prototype.slice.call(px.bytes, s[0] + i * 4, s[0] + i * 4 + 4) : null,
        rgba: f ? [0, 1, 2, 3].map(function (k) { return px.view.getFloat32(f[0] + (i * 4 + k) * 4, true); }) : null,
        covered: cv ? px.bytes[cv[0] + i] === 1 : null
      };
    });
    var k = px.sections.knife;
    v.knife = k ? px.bytes[k[0] + i] === 1 : null;
    return v;
  }

  // ---- summary ----
  function summary() {
    var s = report.summary, h = '';
    h += '<div class="backends">';
    ['ref', 'test'].forEach(function (side) {
      var b = report[side];
      h += '<b>' + side + '</b><span><code>' + esc(b.name) + '</code> — ' + esc(b.renderer || '?') + ', ' + esc(b.version || '?') +
        (b.driver ? ', driver ' + esc(b.driver) : '') + (b.library ? ', <code>' + esc(b.library) + '</code>' : '') +
        (b.cpu_caps && b.cpu_caps.length ? ', CPU ' + esc(b.cpu_caps.join(' ')) : '') + '</span>';
    });
    h += '</div><div class="counts" id="counts">';
    [['cases', 'cases'], ['passed', 'passed'], ['failed', 'failed'], ['xfailed', 'xfail'], ['xpassed', 'xpass'],
     ['crashed', 'crashed'], ['timeouts', 'timeouts'], ['unstable', 'unstable'], ['errors', 'errors']].forEach(function (k) {
      h += '<span data-count="' + k[0] + '"><b>' + s[k[0]] + '</b> ' + k[1] + '</span>';
    });
    h += '</div><div class="counts">';
    var pct = s.pixels ? (100 * s.pixels_differing / s.pixels).toFixed(4) : '0.0000';
    h += '<span><b>' + s.pixels_differing + '</b> of ' + s.pixels + ' pixels differ (' + pct + '%)</span>';
    h += '<span><b>' + s.coverage_mismatch + '</b> coverage mismatches</span>';
    h += '<span>max <b data-count="max_abs_lsb">' + s.max_abs_lsb + '</b> LSB</span>';
    h += '<span><b>' + s.knife_edge_differing + '</b> differing at knife edges</span>';
    h += '<span>run time <b>' + (report.wall_ms / 1000).toFixed(1) + ' s</b></span>';
    h += '<span class="muted">' + esc(report.timestamp) + ' on ' + esc(report.hostname) + ', ffconform ' + esc(report.tool_version) +
      (report.shard ? ', shard ' + esc(report.shard) : '') + '</span>';
    h += '</div>';
    $('summary').innerHTML = h;
    var broken = s.crashed + s.timeouts + s.errors, failing = s.failed + s.xpassed + s.unstable;
    var v = broken ? 'ERROR' : failing ? 'FAILURE' : 'PASS';
    var el = $('verdict');
    el.textContent = v;
    el.className = 'verdict ' + (broken ? 'bg-error' : failing ? 'bg-fail' : 'bg-pass');
  }

  // ---- the table: sort and filter ----
  var severity = { crash: 0, timeout: 1, error: 2, unstable: 3, xpass: 4, fail: 5, xfail: 6, pass: 7 };
  var columns = [
    { key: 'status', label: 'status', get: function (c) { return severity[c.status]; } },
    { key: 'id', label: 'case', get: function (c) { return c.id; } },
    { key: 'max_abs_lsb', label: 'max LSB', num: true, get: function (c) { return c.max_abs_lsb; } },
    { key: 'pixels_differing', label: 'px differ', num: true, get: function (c) { return c.pixels_differing; } },
    { key: 'coverage_mismatch', label: 'coverage', num: true, get: function (c) { return c.coverage_mismatch; } },
    { key: 'knife_edge', label: 'knife edge', num: true, get: function (c) { return c.knife_edge ? c.knife_edge.pixels_differing : null; } },
    { key: 'blame', label: 'blame (top)', get: function (c) { return c.blame ? blameText(c.blame[0]) : null; } },
    { key: 'ref_ms', label: 'ref ms', num: true, get: function (c) { return c.ref_ms; } },
    { key: 'test_ms', label: 'test ms', num: true, get: function (c) { return c.test_ms; } }
  ];
  var sortKey = null, sortDir = 1; // report order until a header is clicked
  function globRegExp(glob) {
    var re = '', i = 0;
    for (; i < glob.length; ++i) {
      var ch = glob[i];
      if (ch === '*') re += '.*';
      else if (ch === '?') re += '.';
      else if (ch === '[') {
        var j = glob.indexOf(']', i + 1);
        if (j < 0) { re += '\\['; continue; }
        var set = glob.slice(i + 1, j).replace(/\\/g, '\\\\');
        if (set[0] === '!') set = '^' + set.slice(1);
        re += '[' + set + ']';
        i = j;
      } else re += ch.replace(/[.+^${}()|\\\/\]]/g, '\\$&');
    }
    return new RegExp('^' + re + '$');
  }
  function visibleCases() {
    var status = $('f-status').value, glob = $('f-id').value.trim(), light = $('f-light').value, term = $('f-term').value;
    var re = null;
    try { re = glob ? globRegExp(glob) : null; } catch (e) { re = null; }
    var list = cases.filter(function (c) {
      if (status && c.status !== status) return false;
      if (re && !re.test(c.id)) return false;
      if (light || term) {
        if (!c.blame) return false;
        var hit = c.blame.some(function (e) {
          return e.share > 0 && (!light || String(e.light) === light) && (!term || e.term === term);
        });
        if (!hit) return false;
      }
      return true;
    });
    if (sortKey) {
      var col = columns.filter(function (k) { return k.key === sortKey; })[0];
      list.sort(function (a, b) {
        var x = col.get(a), y = col.get(b);
        if (x === null || x === undefined) return y === null || y === undefined ? a._index - b._index : 1;
        if (y === null || y === undefined) return -1;
        var d = x < y ? -1 : x > y ? 1 : 0;
        return d ? d * sortDir : a._index - b._index;
      });
    }
    return list;
  }
  function renderTable() {
    var list = visibleCases(), rows = [];
    list.forEach(function (c) {
      rows.push('<tr data-id="' + esc(c.id) + '"' + (selected && selected.id === c.id ? ' class="selected"' : '') + '>' +
        '<td class="st-' + c.status + '">' + c.status + '</td><td class="id">' + esc(c.id) + '</td>' +
        '<td class="num">' + num(c.max_abs_lsb) + '</td><td class="num">' + num(c.pixels_differing) + '</td>' +
        '<td class="num">' + num(c.coverage_mismatch) + '</td><td class="num">' + num(c.knife_edge ? c.knife_edge.pixels_differing : null) + '</td>' +
        '<td>' + (c.blame ? esc(blameText(c.blame[0])) : '') + '</td>' +
        '<td class="num">' + fixed(c.ref_ms, 1) + '</td><td class="num">' + fixed(c.test_ms, 1) + '</td></tr>');
    });
    $('rows').innerHTML = rows.join('');
    $('shown').textContent = list.length + ' of ' + cases.length + ' cases';
    Array.prototype.forEach.call(document.querySelectorAll('table.cases th'), function (th) {
      if (th.dataset.key === sortKey) th.setAttribute('aria-sort', sortDir > 0 ? 'ascending' : 'descending');
      else th.removeAttribute('aria-sort');
    });
  }
  function buildTable() {
    $('head').innerHTML = '<tr>' + columns.map(function (k) {
      return '<th data-key="' + k.key + '" title="click to sort">' + esc(k.label) + '</th>';
    }).join('') + '</tr>';
    $('head').addEventListener('click', function (ev) {
      var th = ev.target.closest('th');
      if (!th) return;
      var col = columns.filter(function (k) { return k.key === th.dataset.key; })[0];
      // A first click sorts numbers largest first (the worst case on top), names and statuses from the top.
      if (sortKey === col.key) sortDir = -sortDir;
      else { sortKey = col.key; sortDir = col.num ? -1 : 1; }
      renderTable();
    });
    $('rows').addEventListener('click', function (ev) {
      var tr = ev.target.closest('tr');
      if (tr) openCase(tr.dataset.id);
    });
    var statuses = {}, lights = {}, terms = {};
    cases.forEach(function (c) {
      statuses[c.status] = true;
      (c.blame || []).forEach(function (e) { if (e.light !== null) lights[e.light] = true; terms[e.term] = true; });
    });
    function options(sel, values, label) {
      $(sel).innerHTML = '<option value="">any</option>' + values.map(function (v) {
        return '<option value="' + esc(v) + '">' + esc(label ? label(v) : v) + '</option>';
      }).join('');
    }
    options('f-status', Object.keys(severity).filter(function (s) { return statuses[s]; }));
    options('f-light', Object.keys(lights).sort(), function (l) { return lightName(Number(l)); });
    options('f-term', Object.keys(terms).sort());
    ['f-status', 'f-light', 'f-term'].forEach(function (id) { $(id).addEventListener('change', renderTable); });
    $('f-id').addEventListener('input', renderTable);
  }

  // ---- the case view ----
  var selected = null, view = { scale: 1, tx: 0, ty: 0 }, flickerTimer = null, showTest = false;
  var kinds = [['ref', 'ref'], ['test', 'test'], ['diff', 'signed diff'], ['heatmap', 'heatmap']];
  function applyTransform() {
    Array.prototype.forEach.call(document.querySelectorAll('#panels .stage'), function (st) {
      st.style.transform = 'translate(' + view.tx + 'px,' + view.ty + 'px) scale(' + view.scale + ')';
    });
  }
  function fit() {
    if (!selected || !selected.width) return;
    var w = selected.width, s = Math.min(288 / w, 288 / (selected.height || w));
    view = { scale: s, tx: (288 - w * s) / 2, ty: (288 - (selected.height || w) * s) / 2 };
    applyTransform();
  }
  function showSide() {
    var p = document.querySelector('#panels .panel[data-kind=ref]');
    if (!p) return;
    p.querySelector('img.side-ref').style.visibility = showTest ? 'hidden' : 'visible';
    p.querySelector('img.side-test').style.visibility = showTest ? 'visible' : 'hidden';
    p.querySelector('.label').textContent = showTest ? 'test (flicker)' : 'ref';
  }
  function blameChart(c) {
    if (!c.blame) return '';
    var h = '<h2>Blame</h2><div class="blame">';
    c.blame.forEach(function (e) {
      h += '<span>' + esc((e.light === null ? '' : lightName(e.light) + ' ') + e.term) + '</span>' +
        '<div><div class="bar" style="width:' + (100 * e.share).toFixed(1) + '%"></div></div>' +
        '<span class="mono">' + (100 * e.share).toFixed(1) + '% · max ' + Number(e.max_abs).toPrecision(3) + '</span>';
    });
    return h + '</div>';
  }
  function vec(v) { return v ? v.map(function (x) { return x === null ? 'null' : Number(x).toPrecision(6); }).join(' ') : ''; }
  function explainHtml(e) {
    var h = '<div class="explain"><b>explain (' + e.pixel.x + ', ' + e.pixel.y + '): ' + esc(e.verdict) + '</b> — ' + esc(e.reason) +
      '<br><span class="muted">terms by ' + esc(e.profile.name) + '</span>';
    var rows = [];
    (e.vertices || []).forEach(function (v) {
      (v.lights || []).forEach(function (l) {
        rows.push('<tr><td>' + v.triangle + '/' + v.vertex + '</td><td>' + esc(l.face || '') + '</td><td>GL_LIGHT' + l.light + '</td><td>' +
          num(l.n_dot_l === null ? '' : Number(l.n_dot_l).toPrecision(6)) + '</td><td>' + num(l.n_dot_h === null ? '' : Number(l.n_dot_h).toPrecision(6)) +
          '</td><td>' + Number(l.spot).toPrecision(6) + '</td><td>' + Number(l.attenuation).toPrecision(6) + '</td><td>' + vec(l.ambient) +
          '</td><td>' + vec(l.diffuse) + '</td><td>' + vec(l.specular) + '</td></tr>');
      });
      rows.push('<tr><td>' + v.triangle + '/' + v.vertex + '</td><td colspan="6">lit colour: ref ' + vec(v.ref_color && v.ref_color.front) +
        ', test ' + vec(v.test_color && v.test_color.front) + (v.colors_differ ? ' (differ)' : '') + '</td><td colspan="3">profile ' + vec(v.color) + '</td></tr>');
    });
    if (rows.length)
      h += '<table><tr><th>tri/vtx</th><th>face</th><th>light</th><th>n·L</th><th>n·H</th><th>spot</th><th>atten.</th><th>ambient</th><th>diffuse</th><th>specular</th></tr>' + rows.join('') + '</table>';
    return h + '</div>';
  }
  function openCase(id) {
    var c = byId[id];
    if (!c) return false;
    selected = { id: id, c: c, width: 0, height: 0, px: null };
    var sec = $('case');
    sec.hidden = false;
    var h = '<h2 id="case-title"><span class="st-' + c.status + '">' + c.status.toUpperCase() + '</span> <span class="mono">' + esc(c.id) + '</span></h2>';
    h += '<div class="muted">' + esc(c.source) + '</div>';
    if (c.message) h += '<div>' + esc(c.message) + '</div>';
    if (c.compared)
      h += '<div class="mono">max ' + c.max_abs_lsb + ' LSB' + (c.max_at ? ' at (' + c.max_at.x + ', ' + c.max_at.y + ') channel ' + c.max_channel : '') +
        '; ' + c.pixels_differing + ' of ' + c.pixels + ' px differ; coverage mismatch ' + c.coverage_mismatch + ' px' +
        (c.knife_edge ? '; knife edge ' + c.knife_edge.pixels + ' px, ' + c.knife_edge.pixels_differing + ' differ' : '') +
        '; tolerance ' + c.tolerance.max_lsb + ' LSB, ' + c.tolerance.max_percent + '%</div>';
    h += blameChart(c);
    var im = c.images;
    if (!im) {
      h += '<p class="muted">No images: ffconform writes them for failing cases (and every case with --keep-images).</p>';
      sec.innerHTML = h;
      markSelected();
      return true;
    }
    h += '<div class="toolbar"><button id="zoom-in" title="or the mouse wheel">zoom +</button><button id="zoom-out">zoom −</button>' +
      '<button id="zoom-fit">fit</button><button id="swap" title="key t">ref ⇄ test</button>' +
      '<label><input type="checkbox" id="flicker"> flicker</label>' +
      '<label><input type="checkbox" id="knife"' + (im.knife ? '' : ' disabled') + '> knife-edge overlay</label>' +
      (c.explain ? '<button id="goto-explained">inspect the explained pixel</button>' : '') +
      '<span class="muted">drag to pan, wheel to zoom</span></div><div class="panels" id="panels">';
    kinds.forEach(function (k) {
      var imgs = k[0] === 'ref'
        ? '<img class="side-ref" alt="ref" src="' + esc(imageUrl(im.ref)) + '"><img class="side-test" alt="test" style="visibility:hidden" src="' + esc(imageUrl(im.test)) + '">'
        : '<img alt="' + k[0] + '" src="' + esc(imageUrl(im[k[0]])) + '">';
      if (im.knife) imgs += '<img class="knife" alt="" style="display:none" src="' + esc(imageUrl(im.knife)) + '">';
      imgs += '<div class="cursor" style="display:none"></div>';
      if (c.explain) imgs += '<div class="mark"></div>';
      h += '<div class="panel" data-kind="' + k[0] + '"><span class="label">' + k[1] + '</span><div class="view"><div class="stage">' + imgs + '</div></div></div>';
    });
    h += '</div><div class="insp"><div id="inspector" class="muted">Move the mouse over an image to read its pixel.</div>' +
      '<div id="explain-at"></div></div>';
    sec.innerHTML = h;
    showTest = false;
    if (flickerTimer) { clearInterval(flickerTimer); flickerTimer = null; }
    var first = sec.querySelector('img.side-ref');
    var ready = function () {
      selected.width = first.naturalWidth; selected.height = first.naturalHeight;
      Array.prototype.forEach.call(sec.querySelectorAll('.stage'), function (st) {
        st.style.width = first.naturalWidth + 'px'; st.style.height = first.naturalHeight + 'px';
      });
      if (c.explain) Array.prototype.forEach.call(sec.querySelectorAll('.mark'), function (m) {
        m.style.left = c.explain.pixel.x + 'px'; m.style.top = (first.naturalHeight - 1 - c.explain.pixel.y) + 'px';
      });
      fit();
    };
    if (first.complete && first.naturalWidth) ready(); else first.addEventListener('load', ready);
    wireCase(c);
    withPixels(c, function (px) { if (selected && selected.c === c) selected.px = px; });
    markSelected();
    return true;
  }
  function markSelected() {
    Array.prototype.forEach.call(document.querySelectorAll('#rows tr'), function (tr) {
      tr.classList.toggle('selected', !!selected && tr.dataset.id === selected.id);
    });
  }
  function zoomAbout(factor, cx, cy) {
    var s = Math.max(0.25, Math.min(64, view.scale * factor));
    factor = s / view.scale;
    view.tx = cx - (cx - view.tx) * factor;
    view.ty = cy - (cy - view.ty) * factor;
    view.scale = s;
    applyTransform();
  }
  function wireCase(c) {
    $('zoom-in').onclick = function () { zoomAbout(2, 144, 144); };
    $('zoom-out').onclick = function () { zoomAbout(0.5, 144, 144); };
    $('zoom-fit').onclick = fit;
    $('swap').onclick = function () { showTest = !showTest; showSide(); };
    $('flicker').onchange = function () {
      if (flickerTimer) { clearInterval(flickerTimer); flickerTimer = null; }
      if (this.checked) flickerTimer = setInterval(function () { showTest = !showTest; showSide(); }, 450);
    };
    $('knife').onchange = function () {
      var on = this.checked;
      Array.prototype.forEach.call(document.querySelectorAll('#panels img.knife'), function (k) { k.style.display = on ? '' : 'none'; });
    };
    if (c.explain) $('goto-explained').onclick = function () { inspect(c.explain.pixel.x, c.explain.pixel.y); };
    var drag = null;
    Array.prototype.forEach.call(document.querySelectorAll('#panels .view'), function (v) {
      v.addEventListener('wheel', function (ev) {
        ev.preventDefault();
        var r = v.getBoundingClientRect();
        zoomAbout(ev.deltaY < 0 ? 1.25 : 0.8, ev.clientX - r.left, ev.clientY - r.top);
      }, { passive: false });
      v.addEventListener('mousedown', function (ev) {
        drag = { x: ev.clientX, y: ev.clientY, tx: view.tx, ty: view.ty, moved: false };
        v.classList.add('dragging');
        ev.preventDefault();
      });
      v.addEventListener('mousemove', function (ev) {
        var r = v.getBoundingClientRect(), cx = ev.clientX - r.left, cy = ev.clientY - r.top;
        if (drag && (ev.buttons & 1)) {
          view.tx = drag.tx + ev.clientX - drag.x; view.ty = drag.ty + ev.clientY - drag.y;
          applyTransform();
          return;
        }
        var col = Math.floor((cx - view.tx) / view.scale), row = Math.floor((cy - view.ty) / view.scale);
        if (selected && selected.height) inspect(col, selected.height - 1 - row);
      });
    });
    window.onmouseup = function () {
      drag = null;
      Array.prototype.forEach.call(document.querySelectorAll('#panels .view'), function (v) { v.classList.remove('dragging'); });
    };
  }
  function rgbaCells(v, digits) {
    if (!v) return '<td colspan="4" class="muted">—</td>';
    return v.map(function (x) { return '<td>' + (digits ? Number(x).toPrecision(digits) : x) + '</td>'; }).join('');
  }
  // The inspector at pixel (x, y), y bottom-up (GL, as report.json's max_at); returns the values shown, or null.
  function inspect(x, y) {
    if (!selected) return null;
    var c = selected.c, px = selected.px, h = selected.height;
    Array.prototype.forEach.call(document.querySelectorAll('#panels .cursor'), function (m) {
      var inside = h && x >= 0 && y >= 0 && x < selected.width && y < h;
      m.style.display = inside ? '' : 'none';
      m.style.left = x + 'px'; m.style.top = (h - 1 - y) + 'px';
    });
    var v = valuesAt(px, x, y), el = $('inspector');
    if (!v) {
      el.innerHTML = px ? '<span class="muted">(' + x + ', ' + y + ') is outside the frame</span>'
                        : '<span class="muted">no pixel values for this case (images/' + '…' + '.pixels.js not loaded)</span>';
      return null;
    }
    var d8 = v.ref.rgba8.map(function (a, k) { return v.test.rgba8[k] - a; });
    var df = v.ref.rgba && v.test.rgba ? v.ref.rgba.map(function (a, k) { return v.test.rgba[k] - a; }) : null;
    var t = '<table id="inspector-table" data-x="' + x + '" data-y="' + y + '"><tr><th>(' + x + ', ' + y + ')</th><th>R</th><th>G</th><th>B</th><th>A</th><th>covered</th></tr>';
    t += '<tr data-row="ref.rgba8"><th>ref RGBA8</th>' + rgbaCells(v.ref.rgba8) + '<td>' + num(v.ref.covered) + '</td></tr>';
    t += '<tr data-row="test.rgba8"><th>test RGBA8</th>' + rgbaCells(v.test.rgba8) + '<td>' + num(v.test.covered) + '</td></tr>';
    t += '<tr data-row="diff.rgba8"><th>test − ref</th>' + rgbaCells(d8) + '<td></td></tr>';
    t += '<tr data-row="ref.float"><th>ref float</th>' + rgbaCells(v.ref.rgba, 7) + '<td></td></tr>';
    t += '<tr data-row="test.float"><th>test float</th>' + rgbaCells(v.test.rgba, 7) + '<td></td></tr>';
    t += '<tr data-row="diff.float"><th>test − ref</th>' + rgbaCells(df, 4) + '<td></td></tr>';
    t += '</table><div>knife edge: <b id="inspector-knife">' + (v.knife === null ? 'not measured' : v.knife ? 'yes' : 'no') + '</b></div>';
    el.innerHTML = t;
    el.className = '';
    var e = c.explain;
    $('explain-at').innerHTML = e && e.pixel.x === x && e.pixel.y === y ? explainHtml(e)
      : e ? '<span class="muted">explain data: pixel (' + e.pixel.x + ', ' + e.pixel.y + '), the worst one (marked blue)</span>' : '';
    v.explained = !!(e && e.pixel.x === x && e.pixel.y === y);
    return v;
  }

  summary();
  buildTable();
  renderTable();
  document.addEventListener('keydown', function (ev) {
    if (ev.key === 't' && selected && document.activeElement.tagName !== 'INPUT') { showTest = !showTest; showSide(); }
  });
  if (location.hash.indexOf('#case=') === 0) openCase(decodeURIComponent(location.hash.slice(6)));
  // A small hook for scripts and tests (docs/report.md): open a case, inspect a pixel, read the shown rows' ids.
  window.ffconformReport = {
    openCase: openCase,
    inspect: inspect,
    pixelsLoaded: function () { return !!(selected && selected.px && selected.height); },
    shownIds: function () { return Array.prototype.map.call(document.querySelectorAll('#rows tr'), function (tr) { return tr.dataset.id; }); },
    loadMs: performance.now()
  };
})();
