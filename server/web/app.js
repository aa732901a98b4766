// The viewer page: submits a mesh through the JS client (clients/js, served as /app/flatcut.js), follows
// the job's progress, shows the service's errors as it words them, and then the result: the 3D model
// with its seams, the 2D pattern, a piece's figures on hover, and every result format to download.
// `/?job=ID` opens a job; `?service=URL` points the page at another flatcutd (which must allow this
// page's origin by CORS).
import { FlatcutClient, FlatcutError, JobFailed } from "./flatcut.js";
import { ModelView } from "./model_view.js";
import { PatternView } from "./pattern_view.js";
import { REASON_COLOURS, objPositions, pieceFigures, pieceOutlines, resultFormats, seamPolylines } from "./result_model.js";

const $ = (id) => document.getElementById(id);
const API_KEY_ITEM = "flatcut.api_key";

const page = {
  job: null,          // the id of the job shown
  watch: null,        // the AbortController of the job being followed
  figures: [],        // pieceFigures() of the result shown
  units: "",
};

const modelView = new ModelView($("model-view"), { onHover: showPiece });
const patternView = new PatternView($("pattern-view"), { onHover: showPiece });

function serviceUrl() {
  return ($("service-url").value.trim() || location.origin).replace(/\/+$/, "");
}

function client() {
  const apiKey = $("api-key").value.trim();
  return new FlatcutClient(serviceUrl(), { apiKey: apiKey || undefined });
}

function showError(error) {
  const problem = error instanceof FlatcutError ? error.problem : {};
  let title = problem.title ?? (error instanceof JobFailed ? `The job ${error.job.state}` : "Something went wrong");
  if (error instanceof FlatcutError && error.status === 0 && !(error instanceof JobFailed)) title = "The service cannot be reached";
  $("error-title").textContent = title;
  $("error-detail").textContent = error instanceof FlatcutError ? error.detail : String(error.message ?? error);
  $("error").hidden = false;
}

function clearError() {
  $("error").hidden = true;
  $("error-title").textContent = "";
  $("error-detail").textContent = "";
}

function showProgress(job) {
  $("job").hidden = false;
  $("job-id").textContent = job.id;
  $("progress").value = job.state === "succeeded" ? 1 : job.progress ?? 0;
  $("stage").textContent = job.state === "running" && job.stage ? `running: ${job.stage}` : job.state;
  $("cancel").disabled = ["succeeded", "failed", "cancelled"].includes(job.state);
}

// The parameters the form sets; empty fields are left to the service's defaults.
function parameters() {
  const params = { strategy: $("strategy").value, max_strain: $("max-strain").value, units: $("units").value };
  if ($("seam-allowance").value !== "") params.seam_allowance = $("seam-allowance").value;
  if (Number($("nest-width").value) > 0) params.nest_width = $("nest-width").value;
  if ($("seams-from").value !== "none") params.seams_from = $("seams-from").value;
  if ($("seams").value.trim()) params.seams = $("seams").value.trim();
  if ($("forbidden").value.trim()) params.forbidden = $("forbidden").value.trim();
  if ($("symmetry").value.trim()) params.symmetry = $("symmetry").value.trim();
  if (!$("auto-cuts").checked) params.auto_cuts = false;
  return params;
}

async function submit(event) {
  event.preventDefault();
  clearError();
  const file = $("mesh-file").files[0];
  if (!file) return showError(new Error("Choose a mesh file first."));
  const format = file.name.split(".").pop().toLowerCase();
  page.watch?.abort();  // a job still followed is left to run; the page shows the new one
  $("job").hidden = true;
  $("result").hidden = true;
  $("submit").disabled = true;
  try {
    const job = await client().submitFile(await file.arrayBuffer(), format, parameters());
    await follow(job.id);
  } catch (error) {
    showError(error);
  } finally {
    $("submit").disabled = false;
  }
}

// Follows a job to its end (progress bar and stage), then shows its result.
async function follow(id) {
  page.watch?.abort();
  const watch = new AbortController();
  page.watch = watch;
  page.job = id;
  $("result").hidden = true;
  const url = new URL(location.href);
  url.searchParams.set("job", id);
  history.replaceState(null, "", url);
  try {
    await client().wait(id, { signal: watch.signal, onProgress: showProgress });
  } catch (error) {
    if (watch.signal.aborted) return;
    if (error instanceof JobFailed) showProgress(error.job);
    if (error instanceof JobFailed && error.job.state === "cancelled") return;
    throw error;
  }
  await showResult(id);
}

async function cancel() {
  if (!page.job) return;
  $("cancel").disabled = true;
  try {
    showProgress(await client().cancel(page.job));
  } catch (error) {
    showError(error);
  }
}

async function showResult(id) {
  const service = client();
  const [result, obj] = await Promise.all([service.result(id, "json"), service.result(id, "obj")]);
  const pattern = result.pattern;
  page.units = pattern.units ?? "";
  page.figures = pieceFigures(result);
  const positions = objPositions(obj);
  const seams = seamPolylines(result, positions);
  $("result").hidden = false;
  modelView.show({
    positions,
    faces: pattern.faces,
    facePiece: pattern.piece,
    faceStrain: result.metrics.face_max_strain ?? [],
    maxStrain: result.params.max_strain ?? 0.05,
    seams,
  });
  modelView.colourBy($("colour-by-strain").checked ? "strain" : "piece");
  patternView.show(pattern.vertices, pieceOutlines(pattern));
  showSummary(result);
  showLegend(seams);
  showDownloads(result, id);
}

function showSummary(result) {
  const pieces = result.pattern.pieces.length;
  const verdict = result.verdict?.good ? "meets its bounds" : `not good: ${(result.verdict?.problems ?? []).join("; ")}`;
  const distortion = result.metrics.area_distortion;
  $("summary").textContent = `${pieces} piece${pieces === 1 ? "" : "s"}, seams ${result.seams.length.toFixed(1)} ${page.units} long, ` +
    `area distortion ${(100 * distortion).toFixed(1)} %; the pattern ${verdict}.`;
}

function showLegend(seams) {
  const counts = new Map();
  for (const seam of seams) counts.set(seam.reason, (counts.get(seam.reason) ?? 0) + 1);
  $("legend").replaceChildren(...[...counts].map(([reason, count]) => {
    const item = document.createElement("li");
    const swatch = document.createElement("span");
    swatch.style.background = REASON_COLOURS[reason];
    item.append(swatch, `${reason.replace("_", " ")} (${count})`);
    return item;
  }));
}

function showDownloads(result, id) {
  const base = `${serviceUrl()}/v1/jobs/${encodeURIComponent(id)}/result`;
  $("downloads").replaceChildren(...resultFormats(result, id).map(({ format, label, file }) => {
    const item = document.createElement("li");
    const link = document.createElement("a");
    link.href = `${base}?format=${encodeURIComponent(format)}`;
    link.download = file;
    link.textContent = label;
    link.dataset.format = format;
    link.addEventListener("click", (event) => download(event, link, format, file));
    item.append(link);
    return item;
  }));
}

// A link downloads by itself from this page's own service without a key. With a key (a header a link
// cannot send) or from another origin (where `download` is ignored), the file is fetched and saved.
async function download(event, link, format, file) {
  const sameOrigin = new URL(link.href).origin === location.origin;
  if (sameOrigin && !$("api-key").value.trim()) return;
  event.preventDefault();
  try {
    const body = await client().result(page.job, format);
    const blob = new Blob([typeof body === "string" || body instanceof Uint8Array ? body : JSON.stringify(body, null, 1)]);
    const url = URL.createObjectURL(blob);
    const save = document.createElement("a");
    save.href = url;
    save.download = file;
    save.click();
    setTimeout(() => URL.revokeObjectURL(url), 10_000);
  } catch (error) {
    showError(error);
  }
}

function showPiece(piece) {
  modelView.highlight(piece);
  patternView.highlight(piece);
  const info = $("piece-info");
  const figures = page.figures[piece];
  if (piece === null || !figures) {
    info.replaceChildren(Object.assign(document.createElement("p"), { textContent: "Point at a piece for its figures." }));
    return;
  }
  const units = page.units;
  const rows = [
    ["Piece", figures.name],
    ["Faces", String(figures.faces)],
    ["Area", figures.area === undefined ? "" : `${figures.area.toFixed(2)} ${units}²`],
    ["Flattening", figures.status ?? ""],
  ];
  if (figures.strain) {
    rows.push(["Strain", `largest ${(100 * figures.strain.largest).toFixed(1)} %, ${(100 * figures.strain.share_over_bound).toFixed(1)} % of the area over the bound (${figures.strain.status})`]);
  }
  for (const seam of figures.seams.slice(0, 8)) {
    rows.push([`Seam ${seam.seam} (${seam.reason})`, `sides ${seam.left.toFixed(2)} and ${seam.right.toFixed(2)} ${units}, differing ${seam.difference.toFixed(3)} ${units}`]);
  }
  if (figures.seams.length > 8) rows.push(["", `and ${figures.seams.length - 8} more seams`]);
  const table = document.createElement("table");
  table.append(...rows.map(([name, value]) => {
    const row = document.createElement("tr");
    const head = document.createElement("th");
    head.scope = "row";
    head.textContent = name;
    const cell = document.createElement("td");
    cell.textContent = value;
    row.append(head, cell);
    return row;
  }));
  info.replaceChildren(table);
}

function listen() {
  $("job-form").addEventListener("submit", submit);
  $("cancel").addEventListener("click", cancel);
  $("fit").addEventListener("click", () => patternView.fit());
  $("colour-by-strain").addEventListener("change", (event) => modelView.colourBy(event.target.checked ? "strain" : "piece"));
  $("api-key").value = sessionStorage.getItem(API_KEY_ITEM) ?? "";
  $("api-key").addEventListener("change", (event) => sessionStorage.setItem(API_KEY_ITEM, event.target.value.trim()));
  const zone = $("drop-zone");
  zone.addEventListener("dragover", (event) => {
    event.preventDefault();
    zone.classList.add("over");
  });
  zone.addEventListener("dragleave", () => zone.classList.remove("over"));
  zone.addEventListener("drop", (event) => {
    event.preventDefault();
    zone.classList.remove("over");
    if (event.dataTransfer.files.length) $("mesh-file").files = event.dataTransfer.files;
  });
}

listen();
const query = new URLSearchParams(location.search);
if (query.get("service")) $("service-url").value = query.get("service");
if (query.get("job")) follow(query.get("job")).catch(showError);
