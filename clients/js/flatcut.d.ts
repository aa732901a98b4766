// Types of flatcut.js, the flatcut service's client for browsers and Node.js 18 or later.

export type ResultFormat = "json" | "protobuf" | "svg" | "obj" | "dxf";
export type MeshFormat = "obj" | "off" | "ply" | "stl";
export type JobState = "queued" | "running" | "succeeded" | "failed" | "cancelled";
export type MeshBytes = string | ArrayBuffer | ArrayBufferView | Blob;

export declare const FORMATS: Readonly<Record<ResultFormat, string>>;
export declare const MESH_TYPES: Readonly<Record<MeshFormat, string>>;

/** Cutting and flattening parameters; README lists each with its range. */
export interface Params {
  strategy?: "strain" | "curvature" | "flips" | "auto";
  units?: string;
  max_strain?: number;
  max_strain_warp?: number;
  max_strain_weft?: number;
  strain_quantile?: number;
  max_cuts?: number;
  min_dart_length?: number;
  min_piece_share?: number;
  max_rounds?: number;
  auto_cuts?: boolean;
  equal_seam_sides?: boolean;
  overlap_free?: boolean;
  seam_stiffness?: number;
  max_flip_cuts?: number;
  seams?: string;
  seams_from?: "none" | "uv" | "groups" | "result";
  seams_result?: string;
  forbidden?: string;
  grain?: string;
  symmetry?: string;
  epsilon_ratio?: number;
  epsilon?: number;
  map?: "adaptive" | "basic" | "exact";
  weld?: "auto" | "tolerance" | "exact" | "off";
  weld_tolerance?: number;
  seam_allowance?: number;
  hem_allowance?: number;
  seam_allowances?: string;
  notch_spacing?: number;
  paper?: "a4" | "letter" | "a0" | "plotter";
  print_scale?: number;
  nest_width?: number;
  nest_gap?: number;
  nest_rotations?: "0" | "0,180" | "0,90,180,270";
  strict?: boolean;
  max_iterations?: number;
  unfold_iterations?: number;
  round_iterations?: number;
  injective_fallback?: boolean;
  max_overlap_cuts?: number;
}

export interface JobStatus {
  id: string;
  state: JobState;
  progress: number;
  stage: string;
  created_at: string;
  started_at?: string | null;
  finished_at?: string | null;
  attempts?: number;
  error?: { code: string; detail: string } | null;
  links?: { self: string; result: string };
}

export interface JobPage {
  jobs: JobStatus[];
  next: string | null;
}

export interface SideNotches {
  arc_lengths: number[];
  points: [number, number][];
}

/** The result document (format "flatcut.result/1"); README describes every field. */
export interface ResultDocument {
  format: "flatcut.result/1";
  input: Record<string, unknown> & { faces: number; vertices: number; file_faces: number };
  params: Params & Record<string, unknown>;
  curvature: Record<string, unknown>;
  seams: {
    length: number;
    edges: [number, number][];
    /** smoothness: the path's 3D length over its length after 10 rounds of smoothing (1: smooth). */
    paths: { vertex: number; vertices: number[]; reason: string; kappa: number; smoothness: number }[];
    /** The paths' smoothness weighted by their 3D lengths. */
    smoothness: number;
    descent_fallbacks: number;
    forbidden_vertices: number;
    forbidden_crossings: number;
    /** With symmetry: seams cut as the mirror images of others. */
    mirror_images: number;
  };
  pattern: {
    units: string;
    vertices: [number, number][];
    faces: [number, number, number][];
    piece: number[];
    pieces: Record<string, number>[];
    source_vertex: number[];
    source_face: number[];
    /** Per seam, the marks to match on each side, from the seam's start. */
    notches: { left: SideNotches; right: SideNotches }[];
    /** The cuts that end inside a piece, which a sewer closes by sewing their legs together. */
    darts: { seam: number; apex: number; mouth: number; left: number; right: number; opening_degrees: number; depth: number }[];
    /** With nest_width: the pieces nested on a strip of fabric that wide. */
    marker?: {
      nested: boolean;
      why: string;
      width: number;
      length: number;
      utilisation: number;
      /** Per piece: turned by `rotation` degrees about the pattern's origin, then moved by `offset`. */
      pieces: { rotation: number; offset: [number, number] }[];
    };
  };
  metrics: {
    area_distortion: number;
    edge_length_distortion: number;
    max_edge_strain: number;
    flipped_triangles: number;
    stretch_l2: number;
    stretch_linf: number;
    outline_crossings: number;  // pairs of outline edges of one piece that cross: 0 = no overlap
    overlap_share: number;  // of the pattern's area, the part lying over another part of its piece
    face_area_ratio: number[];
    face_max_strain: number[];
    seam_sides: Record<string, unknown>[];
  };
  flattening: Record<string, unknown> & { flip_cuts: number; injective_pass: boolean; overlap_cuts: number };
  timings_ms: Record<string, number>;
}

export declare class FlatcutError extends Error {
  /** HTTP status; 0 when the service could not be reached. */
  status: number;
  /** The service's stable code: "invalid-mesh", "queue-full", ... */
  code: string;
  detail: string;
  /** The whole problem+json document. */
  problem: Record<string, unknown>;
}

export declare class JobFailed extends FlatcutError {
  job: JobStatus;
}

export interface CallOptions {
  signal?: AbortSignal;
}

export declare class FlatcutClient {
  constructor(baseUrl?: string, options?: { apiKey?: string; retries?: number; fetch?: typeof fetch });
  submitFile(data: MeshBytes, format: MeshFormat, params?: Params, options?: CallOptions & { idempotencyKey?: string }): Promise<JobStatus>;
  submitArrays(vertices: number[][], faces: number[][], params?: Params, options?: CallOptions & { idempotencyKey?: string }): Promise<JobStatus>;
  flattenFile(data: MeshBytes, format: MeshFormat, params?: Params, options?: CallOptions & { as?: "json" }): Promise<ResultDocument>;
  flattenFile(data: MeshBytes, format: MeshFormat, params: Params, options: CallOptions & { as: "svg" | "obj" | "dxf" }): Promise<string>;
  status(id: string, options?: CallOptions): Promise<JobStatus>;
  /** Rejects with JobFailed for failed or cancelled jobs, with the signal's reason when it aborts. */
  wait(id: string, options?: CallOptions & { onProgress?: (status: JobStatus) => void; pollMs?: number }): Promise<JobStatus>;
  result(id: string, format?: "json", options?: CallOptions): Promise<ResultDocument>;
  result(id: string, format: "svg" | "obj" | "dxf" | "dxf-aama" | "marker-svg" | "marker-dxf", options?: CallOptions): Promise<string>;
  result(id: string, format: "protobuf" | "pdf", options?: CallOptions): Promise<Uint8Array>;
  cancel(id: string, options?: CallOptions): Promise<JobStatus>;
  list(options?: CallOptions & { state?: JobState; limit?: number; after?: string }): Promise<JobPage>;
  jobs(options?: CallOptions & { state?: JobState }): AsyncGenerator<JobStatus, void, undefined>;
}

/** A random version-4 UUID for an Idempotency-Key, also where crypto.randomUUID is missing (plain-http pages, Node 18). */
export function newIdempotencyKey(): Promise<string>;
