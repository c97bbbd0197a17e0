// SPDX-License-Identifier: GPL-3.0-or-later
// hullmap's review page: the textured hull in a three.js viewer, the
// coverage report, and the reviewer's ratings per region, kept in this
// browser as they are typed and downloaded as ratings.json for `hullmap
// review --ratings` to read back. Its data come from data.js
// (window.hullmapReview) and model.js (window.hullmapModelBase64).
'use strict';

(function () {
  const data = window.hullmapReview;
  const coverage = data.coverage;
  const frame = coverage.surface_frame_parameters;
  const storageKey = 'hullmap-ratings:' + data.model_id;
  const LOF = ['0 none', '1 slime only', '2 macrofouling 1-5 %', '3 6-15 %', '4 16-40 %', '5 41-100 %'];
  const IMO = ['0 none', '1 microfouling', '2 light, 1-15 %', '3 medium, 16-40 %', '4 heavy, 41-100 %'];

  function showError(message) {
    const element = document.getElementById('error');
    element.hidden = false;
    element.textContent = 'Error: ' + message;
  }
  window.addEventListener('error', (event) => showError(event.message));

  const fixed = (value, digits) => (value === null || value === undefined ? '' : Number(value).toFixed(digits));

  // Where a world point lies on the hull and its region: the coverage
  // report's own rule (mapping/coverage/surface_frame.h), so that a click
  // on the model picks the region the report counted the point in.
  function locate(p) {
    if (frame.kind === 'unrolled') {
      const d = [p[0] - frame.origin[0], p[1] - frame.origin[1], p[2] - frame.origin[2]];
      const dot = (a) => d[0] * a[0] + d[1] * a[1] + d[2] * a[2];
      return [dot(frame.along), dot(frame.down)];
    }
    const radius = frame.bilge_radius_m;
    const centreY = frame.half_beam_m - radius, centreZ = -frame.draft_m + radius;
    const side = frame.draft_m - radius, bilge = 0.5 * Math.PI * radius;
    const y = p[1], z = p[2];
    if (z >= centreZ) return [p[0], -z];
    if (y <= centreY) return [p[0], side + bilge + (centreY - y)];
    return [p[0], side + radius * Math.atan2(-(z - centreZ), y - centreY)];
  }
  function regionAt(surface) {
    if (frame.kind === 'hull') {
      for (let k = 0; k < frame.niche_areas.length; ++k) {
        const area = frame.niche_areas[k];
        if (surface[0] >= area.x_m[0] && surface[0] < area.x_m[1] && surface[1] >= area.s_m[0] && surface[1] < area.s_m[1]) {
          return k === 0 ? 0 : -k;
        }
      }
    }
    const clamp = (v, high) => Math.min(Math.max(Math.floor(v), 0), high);
    return 1 + 100 * clamp(surface[0], 9999) + clamp(surface[1], 99);
  }

  // The ratings: those `hullmap review --ratings` read, else this
  // browser's last edits of this model, else none.
  const ratings = new Map();
  function loadRatings() {
    let list = data.ratings;
    if (!list) {
      try {
        const saved = JSON.parse(window.localStorage.getItem(storageKey));
        if (saved && saved.format === 'hullmap-ratings/1') list = saved.ratings;
      } catch (error) { /* nothing saved, or storage refused */ }
    }
    for (const rating of list || []) {
      ratings.set(rating.region, {level_of_fouling: rating.level_of_fouling, imo_rating: rating.imo_rating,
                                  note: rating.note || ''});
    }
  }
  function ratingsDocument() {
    return {
      format: 'hullmap-ratings/1',
      dive: data.dive,
      model: data.model_name,
      ratings: coverage.regions.map((region) => {
        const rating = ratings.get(region.region) || {};
        const number = (value) => (value === undefined || value === null || value === '' ? null : Number(value));
        return {region: region.region, name: region.name, level_of_fouling: number(rating.level_of_fouling),
                imo_rating: number(rating.imo_rating), note: rating.note || ''};
      }),
    };
  }
  function keep() {
    try { window.localStorage.setItem(storageKey, JSON.stringify(ratingsDocument())); } catch (error) { /* kept in memory only */ }
    document.getElementById('saved').textContent = 'kept in this browser; download to keep it beside the model';
    summarise();
  }

  // The whole vessel, open hull and niche areas apart: the worst region's
  // rating, and the share of the rated area seen at each rating (the
  // sources fix no single rule; the worst region is what an inspector acts on).
  function summarise() {
    const groups = [['open hull', (region) => !region.niche_area], ['niche areas', (region) => region.niche_area]];
    let html = '<table><tr><th></th><th>regions rated</th><th>worst LoF</th><th>worst IMO</th>' +
               '<th>LoF by area rated</th></tr>';
    for (const [name, member] of groups) {
      const regions = coverage.regions.filter(member);
      let rated = 0, worstLof = null, worstImo = null, area = 0;
      const areaAt = [0, 0, 0, 0, 0, 0];
      for (const region of regions) {
        const rating = ratings.get(region.region);
        const lof = rating && rating.level_of_fouling !== null && rating.level_of_fouling !== undefined &&
                    rating.level_of_fouling !== '' ? Number(rating.level_of_fouling) : null;
        const imo = rating && rating.imo_rating !== null && rating.imo_rating !== undefined &&
                    rating.imo_rating !== '' ? Number(rating.imo_rating) : null;
        if (imo !== null) worstImo = Math.max(worstImo === null ? 0 : worstImo, imo);
        if (lof === null) continue;
        ++rated;
        worstLof = Math.max(worstLof === null ? 0 : worstLof, lof);
        areaAt[lof] += region.area_seen_m2;
        area += region.area_seen_m2;
      }
      const shares = area > 0 ? areaAt.map((a, lof) => (a > 0 ? lof + ': ' + (100 * a / area).toFixed(0) + ' %' : ''))
                                   .filter((text) => text).join(', ') : '';
      html += `<tr><td>${name}</td><td>${rated} of ${regions.length}</td><td>${worstLof === null ? '' : worstLof}</td>` +
              `<td>${worstImo === null ? '' : worstImo}</td><td>${shares}</td></tr>`;
    }
    document.getElementById('vessel').innerHTML = html + '</table>';
  }

  // The regions' table, one row each, with the reviewer's inputs; the
  // selected region is also tinted on the model, once it is loaded.
  const rows = new Map();
  let highlightRegion = () => {};
  function select(region) {
    for (const [id, row] of rows) row.classList.toggle('selected', id === region);
    const row = rows.get(region);
    if (row) row.scrollIntoView({block: 'nearest', inline: 'nearest'});
    window.hullmapSelectedRegion = region;
    highlightRegion(region);
  }
  function buildTable() {
    const body = document.querySelector('#regions tbody');
    for (const region of coverage.regions) {
      const row = document.createElement('tr');
      row.dataset.region = region.region;
      if (region.niche_area) row.classList.add('niche');
      const rating = ratings.get(region.region) || {};
      const suggestion = region.suggested_level_of_fouling;
      row.innerHTML = `<td>${region.name}</td><td>${region.part || ''}</td><td>${fixed(region.area_seen_m2, 3)}</td>` +
                      `<td>${fixed(region.gsd_mm_median, 2)}</td><td>${fixed(region.views_median, 0)}</td>` +
                      `<td>${suggestion === undefined || suggestion === null ? '' : suggestion + (region.partly_seen ? ` (${fixed(100 * region.region_fraction_seen, 0)} % seen)` : '')}</td>`;
      const choice = (labels, value, key) => {
        const cell = document.createElement('td');
        const menu = document.createElement('select');
        menu.className = key;
        menu.add(new Option('-', ''));
        labels.forEach((label, rank) => menu.add(new Option(label, String(rank))));
        menu.value = value === undefined || value === null ? '' : String(value);
        menu.addEventListener('change', () => {
          const entry = ratings.get(region.region) || {note: ''};
          entry[key] = menu.value === '' ? null : Number(menu.value);
          ratings.set(region.region, entry);
          keep();
        });
        cell.appendChild(menu);
        row.appendChild(cell);
      };
      choice(LOF, rating.level_of_fouling, 'level_of_fouling');
      choice(IMO, rating.imo_rating, 'imo_rating');
      const noteCell = document.createElement('td');
      const note = document.createElement('input');
      note.className = 'note';
      note.value = rating.note || '';
      note.addEventListener('input', () => {
        const entry = ratings.get(region.region) || {};
        entry.note = note.value;
        ratings.set(region.region, entry);
        keep();
      });
      noteCell.appendChild(note);
      row.appendChild(noteCell);
      row.addEventListener('click', () => select(region.region));
      body.appendChild(row);
      rows.set(region.region, row);
    }
    const gaps = document.querySelector('#gaps tbody');
    const [along, down] = [coverage.coordinates.along, coverage.coordinates.down];
    for (const gap of coverage.gaps.slice(0, 20)) {
      const row = document.createElement('tr');
      row.innerHTML = `<td>${gap.gap}</td><td>${fixed(gap.area_m2, 4)}</td><td>${fixed(gap.area_imaged_m2, 4)}</td>` +
                      `<td>${along} ${fixed(gap.inside[along + '_m'], 2)} m, ${down} ${fixed(gap.inside[down + '_m'], 2)} m</td>` +
                      `<td>${gap.region_name}</td>`;
      gaps.appendChild(row);
    }
  }

  function download() {
    const blob = new Blob([JSON.stringify(ratingsDocument(), null, 2) + '\n'], {type: 'application/json'});
    const link = document.createElement('a');
    link.href = URL.createObjectURL(blob);
    link.download = 'ratings.json';
    document.body.appendChild(link);
    link.click();
    link.remove();
  }

  // Each triangle of the model's meshes in its region (by its centroid),
  // and a function that tints one region's triangles: a translucent copy
  // of them drawn over the texture.
  function tintRegionsOf(model, scene, render) {
    model.updateMatrixWorld(true);
    const meshes = [];
    model.traverse((object) => {
      if (!object.isMesh) return;
      const position = object.geometry.attributes.position, index = object.geometry.index;
      const corner = (t, k) => (index ? index.getX(3 * t + k) : 3 * t + k);
      const regions = new Int32Array((index ? index.count : position.count) / 3);
      const point = new THREE.Vector3(), centroid = new THREE.Vector3();
      for (let t = 0; t < regions.length; ++t) {
        centroid.set(0, 0, 0);
        for (let k = 0; k < 3; ++k) centroid.add(point.fromBufferAttribute(position, corner(t, k)).applyMatrix4(object.matrixWorld));
        centroid.divideScalar(3);
        regions[t] = regionAt(locate([centroid.x, centroid.y, centroid.z]));
      }
      meshes.push({object, regions, corner});
    });
    const tint = new THREE.MeshBasicMaterial({color: 0xffd040, transparent: true, opacity: 0.4, depthWrite: false,
                                              polygonOffset: true, polygonOffsetFactor: -2, polygonOffsetUnits: -2});
    const overlay = new THREE.Group();
    scene.add(overlay);
    return (region) => {
      overlay.clear();
      let tinted = 0;
      for (const {object, regions, corner} of meshes) {
        const picked = [];
        for (let t = 0; t < regions.length; ++t) {
          if (regions[t] === region) picked.push(corner(t, 0), corner(t, 1), corner(t, 2));
        }
        if (picked.length === 0) continue;
        const geometry = new THREE.BufferGeometry();
        geometry.setAttribute('position', object.geometry.attributes.position);
        geometry.setIndex(picked);
        const copy = new THREE.Mesh(geometry, tint);
        copy.matrixAutoUpdate = false;
        copy.matrix.copy(object.matrixWorld);
        overlay.add(copy);
        tinted += picked.length / 3;
      }
      window.hullmapTintedTriangles = tinted;
      render();
    };
  }

  // The model: decoded from model.js, parsed by three.js's glTF loader,
  // framed from where the dive's cameras looked at it (world z up).
  function showModel() {
    const container = document.getElementById('viewer');
    const renderer = new THREE.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
    renderer.setPixelRatio(window.devicePixelRatio);
    renderer.setSize(container.clientWidth, container.clientHeight);
    renderer.outputEncoding = THREE.sRGBEncoding;
    container.appendChild(renderer.domElement);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0x203040);
    const camera = new THREE.PerspectiveCamera(40, container.clientWidth / container.clientHeight, 0.005, 1000);
    camera.up.set(0, 0, 1);
    const controls = new THREE.OrbitControls(camera, renderer.domElement);
    const marker = new THREE.Mesh(new THREE.SphereGeometry(1, 16, 12), new THREE.MeshBasicMaterial({color: 0xff2060}));
    marker.visible = false;
    scene.add(marker);
    const render = () => renderer.render(scene, camera);
    controls.addEventListener('change', render);

    const text = window.hullmapModelBase64;
    const bytes = new Uint8Array(text.length * 3 / 4 - (text.endsWith('==') ? 2 : text.endsWith('=') ? 1 : 0));
    const decoded = atob(text);
    for (let i = 0; i < bytes.length; ++i) bytes[i] = decoded.charCodeAt(i);
    new THREE.GLTFLoader().parse(bytes.buffer, '', (gltf) => {
      scene.add(gltf.scene);
      const box = new THREE.Box3().setFromObject(gltf.scene);
      const sphere = box.getBoundingSphere(new THREE.Sphere());
      const target = new THREE.Vector3(...coverage.viewpoint.target);
      const towards = new THREE.Vector3(...coverage.viewpoint.from).sub(target).normalize();
      const distance = sphere.radius / Math.sin(THREE.MathUtils.degToRad(camera.fov / 2));
      camera.position.copy(target).addScaledVector(towards, distance);
      camera.near = distance / 100;
      camera.far = distance * 10;
      camera.updateProjectionMatrix();
      controls.target.copy(target);
      controls.update();
      marker.scale.setScalar(sphere.radius / 80);
      highlightRegion = tintRegionsOf(gltf.scene, scene, render);
      render();
      window.hullmapReviewReady = {seconds: performance.now() / 1000};
    }, (error) => showError('the model cannot be read: ' + error.message));

    // A click (not a drag) on the hull picks the region there.
    const raycaster = new THREE.Raycaster();
    let down = null;
    renderer.domElement.addEventListener('pointerdown', (event) => { down = [event.clientX, event.clientY]; });
    renderer.domElement.addEventListener('pointerup', (event) => {
      if (!down || Math.hypot(event.clientX - down[0], event.clientY - down[1]) > 4) return;
      const bounds = renderer.domElement.getBoundingClientRect();
      const pointer = new THREE.Vector2(((event.clientX - bounds.left) / bounds.width) * 2 - 1,
                                        -((event.clientY - bounds.top) / bounds.height) * 2 + 1);
      raycaster.setFromCamera(pointer, camera);
      const hit = raycaster.intersectObjects(scene.children, true).find((h) => h.object !== marker);
      if (!hit) return;
      marker.position.copy(hit.point);
      marker.visible = true;
      render();
      select(regionAt(locate([hit.point.x, hit.point.y, hit.point.z])));
    });
  }

  document.getElementById('title').textContent = 'Hull review: ' + data.dive;
  document.getElementById('figures').textContent =
      `${fixed(coverage.area_seen_m2, 3)} m² of ${fixed(coverage.area_m2, 3)} m² seen by one view or more, ` +
      `${fixed(coverage.area_seen_2_views_m2, 3)} m² by two; ${fixed(coverage.area_at_gsd_m2, 3)} m² seen well ` +
      `(GSD <= ${fixed(coverage.gsd_mm, 2)} mm, angle <= ${fixed(coverage.max_angle_deg, 0)} degrees); median GSD ` +
      `${fixed(coverage.gsd_mm_median, 2)} mm; ${coverage.gaps_count} gaps, ${fixed(coverage.gaps_area_m2, 3)} m²`;
  loadRatings();
  buildTable();
  summarise();
  document.getElementById('download').addEventListener('click', download);
  showModel();
})();
