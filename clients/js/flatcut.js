// Client of the flatcut service for browsers and Node.js 18 or later: an ES module on `fetch`, no dependencies.
// Types in flatcut.d.ts. Every submission carries an Idempotency-Key (a new UUID unless one is given),
// so it is retried after a dropped connection, a 429 or a 503 without making a second job.
//
//   import { FlatcutClient } from "./flatcut.js";
//   const client = new FlatcutClient("http://localhost:8080");
//   const job = await client.submitFile(await file.arrayBuffer(), "obj", { strategy: "auto" });
//   await client.wait(job.id, { onProgress: (s) => console.log(s.stage, s.progress) });
//   const svg = await client.result(job.id, "svg");   // a string; "json" gives the document

export const FORMATS = Object.freeze({
  json: "application/json",
  protobuf: "application/x-protobuf",
  svg: "image/svg+xml",
  obj: "model/obj",
  dxf: "image/vnd.dxf",
});
export const MESH_TYPES = Object.freeze({ obj: "model/obj", off: "model/off", ply: "model/ply", stl: "model/stl" });
const FINAL = new Set(["succeeded", "failed", "cancelled"]);
const TEXT_FORMATS = new Set(["svg", "obj", "dxf", "dxf-aama", "marker-svg", "marker-dxf"]);

/** An error answered by the service (problem+json), or a failure to reach it (status 0). */
export class FlatcutError extends Error {
  constructor(status, code, detail, problem = {}) {
    super(status ? `${status} ${code}: ${detail}` : `${code}: ${detail}`);
    this.name = "FlatcutError";
    this.status = status;
    this.code = code;
    this.detail = detail;
    this.problem = problem;
  }
}

/** A job that ended failed or cancelled; `job` is its last status. */
export class JobFailed extends FlatcutError {
  constructor(job) {
    const error = job.error ?? {};
    super(0, error.code ?? job.state, error.detail ?? `job ${job.id} ${job.state}`, error);
    this.name = "JobFailed";
    this.job = job;
  }
}

export class FlatcutClient {
  /**
   * @param {string} baseUrl e.g. "http://localhost:8080" (a path prefix behind a proxy is kept)
   * @param {{apiKey?: string, retries?: number, fetch?: typeof fetch}} [options]
   */
  constructor(baseUrl = "http://localhost:8080", { apiKey, retries = 3, fetch: fetchImpl } = {}) {
    this.baseUrl = baseUrl.replace(/\/+$/, "");
    this.apiKey = apiKey;
    this.retries = retries;
    this.fetch = fetchImpl ?? globalThis.fetch.bind(globalThis);
  }

  /** Submits a mesh file's bytes (OBJ, OFF, PLY, STL); parameters go in the query. */
  submitFile(data, format, params = {}, { idempotencyKey, signal } = {}) {
    const type = MESH_TYPES[format];
    if (!type) throw new TypeError(`unknown mesh format '${format}' (obj, off, ply, stl)`);
    return this.#submit("/v1/jobs", data, { "Content-Type": type }, params, idempotencyKey, signal);
  }

  /** Submits a mesh as arrays: vertices [[x,y,z],...], faces [[i,j,k],...] (0-based). */
  submitArrays(vertices, faces, params = {}, { idempotencyKey, signal } = {}) {
    const body = JSON.stringify({ mesh: { vertices, faces }, params });
    return this.#submit("/v1/jobs", body, { "Content-Type": "application/json" }, {}, idempotencyKey, signal);
  }

  /** The synchronous form (POST /v1/flatten) for small meshes: the result itself. */
  async flattenFile(data, format, params = {}, { as = "json", signal } = {}) {
    const response = await this.#request("POST", "/v1/flatten", {
      body: data,
      headers: { "Content-Type": MESH_TYPES[format], Accept: FORMATS[as] },
      query: params,
      signal,
    });
    return readResult(response, as);
  }

  /** The job's status: id, state, progress, stage, times, error. */
  async status(id, { signal } = {}) {
    return (await this.#request("GET", `/v1/jobs/${encodeURIComponent(id)}`, { signal })).json();
  }

  /**
   * Polls until the job is final and returns its status; rejects with JobFailed if it failed or was
   * cancelled, and with the signal's reason if `signal` aborts (AbortSignal.timeout(ms) for a limit).
   */
  async wait(id, { signal, onProgress, pollMs = 250 } = {}) {
    for (;;) {
      const job = await this.status(id, { signal });
      onProgress?.(job);
      if (FINAL.has(job.state)) {
        if (job.state !== "succeeded") throw new JobFailed(job);
        return job;
      }
      await sleep(pollMs, signal);
      pollMs = Math.min(pollMs * 1.5, 2000);
    }
  }

  /** The result: the document for "json", a string for "svg", "obj", "dxf", "dxf-aama", "marker-svg", "marker-dxf", bytes for "protobuf" and "pdf". */
  async result(id, format = "json", { signal } = {}) {
    const response = await this.#request("GET", `/v1/jobs/${encodeURIComponent(id)}/result`, { query: { format }, signal });
    return readResult(response, format);
  }

  /** Cancels: a queued job at once, a running one at its next stage. Resolves to its status. */
  async cancel(id, { signal } = {}) {
    return (await this.#request("DELETE", `/v1/jobs/${encodeURIComponent(id)}`, { signal })).json();
  }

  /** A page of jobs, oldest first: {jobs, next}. */
  async list({ state, limit, after, signal } = {}) {
    const query = Object.fromEntries(Object.entries({ state, limit, after }).filter(([, v]) => v !== undefined));
    return (await this.#request("GET", "/v1/jobs", { query, signal })).json();
  }

  /** Every job (with `state`, if given), page after page. */
  async *jobs({ state, signal } = {}) {
    let after;
    do {
      const page = await this.list({ state, after, signal });
      yield* page.jobs;
      after = page.next ?? undefined;
    } while (after);
  }

  async #submit(path, body, headers, query, idempotencyKey, signal) {
    const key = idempotencyKey ?? (await newIdempotencyKey());
    for (let attempt = 0; ; ++attempt) {
      try {
        const response = await this.#request("POST", path, { body, headers: { ...headers, "Idempotency-Key": key }, query, signal });
        return await response.json();
      } catch (error) {
        // The same key makes the retry safe: at worst it returns the job the first try made.
        const retriable = error instanceof FlatcutError && [0, 429, 503].includes(error.status) && !signal?.aborted;
        if (!retriable || attempt >= this.retries) throw error;
        await sleep(Math.min(Number(error.problem.retry_after ?? attempt + 1), 10) * 1000, signal);
      }
    }
  }

  async #request(method, path, { body, headers = {}, query, signal } = {}) {
    let url = this.baseUrl + path;
    const search = new URLSearchParams(Object.entries(query ?? {}).map(([k, v]) => [k, String(v)])).toString();
    if (search) url += "?" + search;
    if (this.apiKey) headers = { ...headers, Authorization: `Bearer ${this.apiKey}` };
    let response;
    try {
      response = await this.fetch(url, { method, body, headers, signal });
    } catch (error) {
      if (signal?.aborted) throw error;
      throw new FlatcutError(0, "unreachable", `${method} ${url}: ${error.cause?.message ?? error.message}`);
    }
    if (!response.ok) throw await problemOf(response);
    return response;
  }
}

async function problemOf(response) {
  const text = await response.text();
  let problem;
  try {
    problem = JSON.parse(text);
  } catch {
    problem = { detail: text.trim() || response.statusText };
  }
  const retryAfter = response.headers.get("Retry-After");
  if (retryAfter && /^\d+$/.test(retryAfter)) problem.retry_after ??= Number(retryAfter);
  return new FlatcutError(response.status, problem.code ?? `http-${response.status}`, problem.detail ?? response.statusText, problem);
}

async function readResult(response, format) {
  if (format === "json") return response.json();
  if (TEXT_FORMATS.has(format)) return response.text();
  return new Uint8Array(await response.arrayBuffer());
}

/**
 * A random version-4 UUID. crypto.randomUUID is missing on plain-http pages other than localhost (it
 * needs a secure context) and Node 18 has no global `crypto` at all; getRandomValues serves the first,
 * node:crypto the second.
 */
export async function newIdempotencyKey() {
  const webCrypto = globalThis.crypto ?? (await import("node:crypto")).webcrypto;
  if (typeof webCrypto.randomUUID === "function") return webCrypto.randomUUID();
  const bytes = webCrypto.getRandomValues(new Uint8Array(16));
  bytes[6] = (bytes[6] & 0x0f) | 0x40;  // version 4
  bytes[8] = (bytes[8] & 0x3f) | 0x80;  // RFC 9562 variant
  const hex = Array.from(bytes, (b) => b.toString(16).padStart(2, "0")).join("");
  return `${hex.slice(0, 8)}-${hex.slice(8, 12)}-${hex.slice(12, 16)}-${hex.slice(16, 20)}-${hex.slice(20)}`;
}

function sleep(ms, signal) {
  return new Promise((resolve, reject) => {
    if (signal?.aborted) return reject(signal.reason);
    const timer = setTimeout(() => {
      signal?.removeEventListener("abort", onAbort);
      resolve();
    }, ms);
    const onAbort = () => {
      clearTimeout(timer);
      reject(signal.reason);
    };
    signal?.addEventListener("abort", onAbort, { once: true });
  });
}
