/// <reference types="vite-plugin-pwa/client" />
// Modules the build makes (vite plugins in web/build/).

/** One validating function per schema in public/schema/, compiled at build time (web/build/schema-validators.ts). */
declare module 'virtual:schema-validators' {
  import type { ErrorObject } from 'ajv';
  interface Validator {
    (data: unknown): boolean;
    /** The first error of the last call that failed (allErrors is off). */
    errors?: ErrorObject[] | null;
  }
  export const genome: Validator;
  export const path: Validator;
}
