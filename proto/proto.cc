// The generated code of proto/*.proto is this library; this file gives it a translation unit
// of its own so the target exists whatever the schema count.
