//! The table of diagnostic codes: every distinct condition the tool reports, its stable
//! SCREAMING_SNAKE name, its class (which fixes the severity and the error kind) and a
//! one-line meaning.
//!
//! A code names a condition, not a wording: a message may change, its code does not. The
//! list of codes in docs/diagnostics.md is checked against [`Code::ALL`] by a test, so the
//! two cannot drift; adding a condition means adding a row here and a line there.

use super::ErrorKind;

/// Whether a diagnostic stops the file (`error`) or is reported and the work goes on
/// (`warning`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Severity {
    /// The file is not processed; the command exits 2.
    Error,
    /// Legal but suspicious; the file is processed.
    Warning,
}

impl Severity {
    /// `"error"` or `"warning"`, as in the JSON outputs.
    pub fn name(self) -> &'static str {
        match self {
            Severity::Error => "error",
            Severity::Warning => "warning",
        }
    }
}

/// What a code is: an error of one [`ErrorKind`], or a warning.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Class {
    /// An error of this kind.
    Error(ErrorKind),
    /// A warning.
    Warning,
}

impl Class {
    /// The severity of diagnostics of this class.
    pub fn severity(self) -> Severity {
        match self {
            Class::Error(_) => Severity::Error,
            Class::Warning => Severity::Warning,
        }
    }
}

const INPUT: Class = Class::Error(ErrorKind::Input);
const LIMIT: Class = Class::Error(ErrorKind::Limit);
const USAGE: Class = Class::Error(ErrorKind::Usage);
const IO: Class = Class::Error(ErrorKind::Io);
const WARNING: Class = Class::Warning;

macro_rules! codes {
    ($($variant:ident = $name:literal, $class:ident, $meaning:literal;)*) => {
        /// A stable diagnostic code; [`Code::name`] is what users see and match on.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Code {
            $(#[doc = $meaning] $variant,)*
        }

        impl Code {
            /// Every code, in table order.
            pub const ALL: &'static [Code] = &[$(Code::$variant),*];

            /// The stable SCREAMING_SNAKE name (`TIMES_NOT_INCREASING`).
            pub fn name(self) -> &'static str {
                match self { $(Code::$variant => $name,)* }
            }

            /// Error of which kind, or warning.
            pub fn class(self) -> Class {
                match self { $(Code::$variant => $class,)* }
            }

            /// What the condition is, in one line.
            pub fn meaning(self) -> &'static str {
                match self { $(Code::$variant => $meaning,)* }
            }
        }
    };
}

codes! {
    // The command line.
    NoInput = "NO_INPUT", USAGE, "No input file or folder was given.";
    InvalidOption = "INVALID_OPTION", USAGE, "An option's value is outside what it accepts.";
    MissingOption = "MISSING_OPTION", USAGE, "The command needs an option that was not given (a destination, an output, a channel).";
    OptionConflict = "OPTION_CONFLICT", USAGE, "Options that cannot be used together, or an option that does not apply to this output.";
    InvalidOutputName = "INVALID_OUTPUT_NAME", USAGE, "The output name does not end in .glb or .gltf, or is not UTF-8 text.";
    OutputCollision = "OUTPUT_COLLISION", USAGE, "Two inputs would be written to the same output file.";
    OutputOverwritesInput = "OUTPUT_OVERWRITES_INPUT", USAGE, "An output file would replace a file that an input still reads.";
    InPlaceForeignFile = "IN_PLACE_FOREIGN_FILE", USAGE, "--in-place would replace a file that this asset does not read.";
    NoChannelMatches = "NO_CHANNEL_MATCHES", USAGE, "No animation channel matches the --channel selector (or the file has none).";
    ChannelAmbiguous = "CHANNEL_AMBIGUOUS", USAGE, "--channel matches several channels where one is needed.";
    WrongTrackKind = "WRONG_TRACK_KIND", USAGE, "A library call asked for the curve of a track of another kind (vector or rotation).";
    ThreadPoolFailed = "THREAD_POOL_FAILED", USAGE, "The worker threads could not be started.";
    // Files.
    IoError = "IO_ERROR", IO, "Reading or writing a file failed at the operating-system level.";
    NotAFile = "NOT_A_FILE", INPUT, "The input is not a regular file (a folder, FIFO or device).";
    FileTooLarge = "FILE_TOO_LARGE", LIMIT, "The input file is larger than the tool reads.";
    // The GLB container.
    GlbTooShort = "GLB_TOO_SHORT", INPUT, "The file is shorter than a GLB header.";
    GlbBadMagic = "GLB_BAD_MAGIC", INPUT, "The GLB header's magic is not 'glTF'.";
    GlbBadVersion = "GLB_BAD_VERSION", INPUT, "The GLB container version is not 2.";
    GlbLengthMismatch = "GLB_LENGTH_MISMATCH", INPUT, "The GLB header's total length is not the file's length.";
    GlbChunkTruncated = "GLB_CHUNK_TRUNCATED", INPUT, "A GLB chunk (header or data) runs past the end of the file.";
    GlbFirstChunkNotJson = "GLB_FIRST_CHUNK_NOT_JSON", INPUT, "The first GLB chunk is not the JSON chunk.";
    GlbChunkOrder = "GLB_CHUNK_ORDER", INPUT, "A second JSON chunk, or a BIN chunk that is not the second chunk.";
    GlbNoJsonChunk = "GLB_NO_JSON_CHUNK", INPUT, "The GLB file has no JSON chunk.";
    GlbUnknownChunk = "GLB_UNKNOWN_CHUNK", WARNING, "A GLB chunk of an unknown type, ignored.";
    GlbChunkUnaligned = "GLB_CHUNK_UNALIGNED", WARNING, "A GLB chunk length that is not a multiple of 4.";
    GlbBinUnused = "GLB_BIN_UNUSED", WARNING, "The GLB BIN chunk is not used by the first buffer and is ignored.";
    GlbBinTooShort = "GLB_BIN_TOO_SHORT", INPUT, "The first buffer's byteLength is more than the GLB BIN chunk holds.";
    GlbBinTooLong = "GLB_BIN_TOO_LONG", WARNING, "The GLB BIN chunk is longer than the first buffer's byteLength plus padding.";
    GlbOutputTooLarge = "GLB_OUTPUT_TOO_LARGE", LIMIT, "The output would exceed the 4 GiB a .glb can hold.";
    // The JSON document.
    EmptyFile = "EMPTY_FILE", INPUT, "The file, or its GLB JSON chunk, is empty.";
    JsonBom = "JSON_BOM", WARNING, "The JSON starts with a byte-order mark, which glTF forbids; ignored.";
    JsonSyntax = "JSON_SYNTAX", INPUT, "The JSON is malformed or ends too early.";
    JsonNotObject = "JSON_NOT_OBJECT", INPUT, "The document is not a JSON object.";
    AssetVersionMissing = "ASSET_VERSION_MISSING", WARNING, "asset or asset.version is missing; glTF 2.0 is assumed.";
    UnsupportedVersion = "UNSUPPORTED_VERSION", INPUT, "asset.version or asset.minVersion is not a glTF 2.x version.";
    WrongType = "WRONG_TYPE", INPUT, "A property has the wrong JSON type (a string where a number belongs, a negative index...).";
    RequiredMissing = "REQUIRED_MISSING", INPUT, "A property glTF requires is missing.";
    IndexOutOfRange = "INDEX_OUT_OF_RANGE", INPUT, "An index refers to an object (accessor, bufferView, buffer, sampler...) that does not exist.";
    // Extensions.
    ExtensionUnsupported = "EXTENSION_UNSUPPORTED", INPUT, "The asset needs an extension this tool cannot decode (compressed data).";
    ExtensionRequiredUnknown = "EXTENSION_REQUIRED_UNKNOWN", INPUT, "A required extension this tool does not know.";
    ExtensionRequiredNotUsed = "EXTENSION_REQUIRED_NOT_USED", WARNING, "An extension in extensionsRequired is missing from extensionsUsed.";
    ExtensionUnknown = "EXTENSION_UNKNOWN", WARNING, "An unknown extension, passed through verbatim.";
    ExtensionMayHoldIndices = "EXTENSION_MAY_HOLD_INDICES", WARNING, "An unknown extension holds integers that may be indices, so unused data is not removed.";
    // Buffers.
    BufferTooLarge = "BUFFER_TOO_LARGE", LIMIT, "A buffer, or all buffers together, are larger than the tool holds in memory.";
    BufferUriMissing = "BUFFER_URI_MISSING", INPUT, "A buffer has no uri (only the first buffer of a GLB file may omit it).";
    BufferUriInvalid = "BUFFER_URI_INVALID", INPUT, "A buffer uri is absolute, has a scheme, leaves the asset's folder, or is a malformed data: URI.";
    BufferFileMissing = "BUFFER_FILE_MISSING", INPUT, "A buffer's file does not exist next to the asset.";
    BufferFileUnreadable = "BUFFER_FILE_UNREADABLE", INPUT, "A buffer's file is not a regular file, cannot be read, or is shorter than its byteLength.";
    BufferTooShort = "BUFFER_TOO_SHORT", INPUT, "A buffer's data is shorter than its byteLength.";
    DataUriMediaType = "DATA_URI_MEDIA_TYPE", WARNING, "A buffer's data: URI declares a media type glTF does not list for buffers.";
    // Accessors and buffer views.
    ComponentTypeInvalid = "COMPONENT_TYPE_INVALID", INPUT, "An accessor's componentType is not a glTF component type, or not one this use allows.";
    AccessorTypeInvalid = "ACCESSOR_TYPE_INVALID", INPUT, "An accessor's type is not a glTF accessor type.";
    AccessorCountZero = "ACCESSOR_COUNT_ZERO", INPUT, "An accessor's count is 0.";
    NormalizedInvalid = "NORMALIZED_INVALID", INPUT, "normalized is true on a component type that cannot be normalized.";
    ByteStrideInvalid = "BYTE_STRIDE_INVALID", INPUT, "A byteStride that is not a multiple of 4 in 4..=252, smaller than an element, or not a multiple of the component size.";
    BufferViewOutOfBounds = "BUFFER_VIEW_OUT_OF_BOUNDS", INPUT, "A bufferView's bytes are outside its buffer.";
    AccessorOutOfBounds = "ACCESSOR_OUT_OF_BOUNDS", INPUT, "An accessor's (or its sparse part's) data runs past the end of its bufferView.";
    AccessorMisaligned = "ACCESSOR_MISALIGNED", INPUT, "An accessor's byteOffset is not a multiple of its component size.";
    AccessorTooLarge = "ACCESSOR_TOO_LARGE", LIMIT, "An accessor's size overflows, or it would be zero-filled beyond the tool's limit.";
    SparseCountInvalid = "SPARSE_COUNT_INVALID", INPUT, "sparse.count is not between 1 and the accessor's count.";
    SparseIndexOutOfRange = "SPARSE_INDEX_OUT_OF_RANGE", INPUT, "A sparse index is not below the accessor's count.";
    SparseIndicesNotIncreasing = "SPARSE_INDICES_NOT_INCREASING", INPUT, "Sparse indices are not strictly increasing.";
    SparseStrided = "SPARSE_STRIDED", INPUT, "A sparse part's bufferView has a byteStride.";
    // Animations.
    UnknownInterpolation = "UNKNOWN_INTERPOLATION", INPUT, "A sampler's interpolation is not LINEAR, STEP or CUBICSPLINE.";
    InputNotScalarFloat = "INPUT_NOT_SCALAR_FLOAT", INPUT, "A sampler's input accessor is not SCALAR FLOAT.";
    OutputTypeMismatch = "OUTPUT_TYPE_MISMATCH", INPUT, "A sampler's output accessor has the wrong type or component type for its target.";
    AnimationDataStrided = "ANIMATION_DATA_STRIDED", INPUT, "Keyframe data has a byteStride; it must be tightly packed.";
    CubicTooFewKeys = "CUBIC_TOO_FEW_KEYS", INPUT, "A CUBICSPLINE sampler has fewer than 2 keys.";
    NoKeys = "NO_KEYS", INPUT, "A sampler has no keys, or its values no components.";
    TimeNotFinite = "TIME_NOT_FINITE", INPUT, "A key time is NaN or infinite.";
    TimeNegative = "TIME_NEGATIVE", INPUT, "A key time is negative.";
    TimesNotIncreasing = "TIMES_NOT_INCREASING", INPUT, "Key times are not strictly increasing.";
    OutputCountMismatch = "OUTPUT_COUNT_MISMATCH", INPUT, "A sampler's output count does not match its keys and target.";
    ValueNotFinite = "VALUE_NOT_FINITE", INPUT, "A key value is NaN or infinite.";
    RotationKeyZero = "ROTATION_KEY_ZERO", INPUT, "A rotation key is a zero (or non-finite) quaternion, which is no rotation.";
    RotationNotUnit = "ROTATION_NOT_UNIT", WARNING, "Rotation keys that are not unit length; they are normalized.";
    SamplerSharedMismatch = "SAMPLER_SHARED_MISMATCH", INPUT, "A sampler shared by channels whose targets need different values.";
    SamplerUnused = "SAMPLER_UNUSED", WARNING, "A sampler no channel uses.";
    AnimationNoChannels = "ANIMATION_NO_CHANNELS", WARNING, "An animation without channels.";
    UnknownTargetPath = "UNKNOWN_TARGET_PATH", INPUT, "A channel's target path is not translation, rotation, scale, weights or pointer.";
    DuplicateTarget = "DUPLICATE_TARGET", INPUT, "Two channels of one animation animate the same target: a node and path, or one property (or overlapping ones) through KHR_animation_pointer, with different keys.";
    DuplicatePointerTarget = "DUPLICATE_POINTER_TARGET", WARNING, "Two channels of one animation animate the same property through KHR_animation_pointer; both are kept.";
    DuplicateTargetSameKeys = "DUPLICATE_TARGET_SAME_KEYS", WARNING, "Two channels of one animation animate the same target with the same interpolation, times and values: one curve, baked for both.";
    PointerUnresolved = "POINTER_UNRESOLVED", INPUT, "A KHR_animation_pointer pointer names an object, array element or property the document does not have (and the property has no default).";
    PointerNotInObjectModel = "POINTER_NOT_IN_OBJECT_MODEL", WARNING, "A pointer names a property the glTF Asset Object Model does not define; its channel is kept unbaked.";
    PointerUntyped = "POINTER_UNTYPED", WARNING, "A pointer into an extension or extras the tool has no type table for; baked component-wise as a float vector.";
    PointerTypeMismatch = "POINTER_TYPE_MISMATCH", INPUT, "A pointer channel's accessor or interpolation does not fit its property's Object Model type (an int or bool property must be STEP).";
    RangeClamped = "RANGE_CLAMPED", WARNING, "Baked samples of a property left its Object Model range (with --overshoot allow) and were clamped to it.";
    ReduceBoundUnmet = "REDUCE_BOUND_UNMET", WARNING, "With --reduce, neighbouring grid samples stray further from the curve than the bound; those spans are kept as they are (raise --fps).";
    ChannelNoNode = "CHANNEL_NO_NODE", WARNING, "A channel without a target node, ignored.";
    PointerInvalid = "POINTER_INVALID", INPUT, "A KHR_animation_pointer pointer is not a JSON pointer.";
    PointerWithNode = "POINTER_WITH_NODE", WARNING, "A pointer channel also has a node, which is ignored.";
    PointerTargetMissing = "POINTER_TARGET_MISSING", WARNING, "A pointer refers to a property that is not in the document.";
    PointerIndexOutOfRange = "POINTER_INDEX_OUT_OF_RANGE", INPUT, "A pointer refers to an object (node, material...) that does not exist.";
    WeightsWithoutTargets = "WEIGHTS_WITHOUT_TARGETS", INPUT, "Morph weights are animated on a node without a mesh, or a mesh without morph targets.";
    MorphTargetCountMismatch = "MORPH_TARGET_COUNT_MISMATCH", INPUT, "Primitives of one mesh, or its weights, disagree on the number of morph targets.";
    // The bake.
    TimeRangeInvalid = "TIME_RANGE_INVALID", INPUT, "An animation's time range is not finite and ordered.";
    TooManySamples = "TOO_MANY_SAMPLES", LIMIT, "The bake would take more samples, or bytes of samples, than the tool's limit; lower --fps.";
    SampleTimesCollide = "SAMPLE_TIMES_COLLIDE", WARNING, "Sample times that collide after f32 rounding; the duplicates are dropped.";
    NoRegularKeyRate = "NO_REGULAR_KEY_RATE", WARNING, "--fps source on an animation whose keys lie on no regular grid; it is baked at 30 fps.";
    LoopEndsDiffer = "LOOP_ENDS_DIFFER", WARNING, "--ends loop on a track whose ends differ; its ends use reflect.";
    CurveNotFinite = "CURVE_NOT_FINITE", INPUT, "The curve overshoots beyond f32 (keys too close together with --overshoot allow).";
    // Images (warnings: the image is kept as it is).
    ImageUriInvalid = "IMAGE_URI_INVALID", WARNING, "An image uri that is not a valid percent-encoded URI; kept as it is.";
    ImageUriNotRelative = "IMAGE_URI_NOT_RELATIVE", WARNING, "An image uri that is not a plain relative file reference (a drive path, a query, a climb above the root...); kept as it is.";
    ImageNotFound = "IMAGE_NOT_FOUND", WARNING, "An image file that does not exist; its uri is kept as it is.";
    ImageNoRelativePath = "IMAGE_NO_RELATIVE_PATH", WARNING, "No relative path from the output's folder to an image; its uri is kept.";
    ImageDataUriNotBase64 = "IMAGE_DATA_URI_NOT_BASE64", WARNING, "An image data: URI that is not base64; kept as it is.";
    ImageMimeTypeMismatch = "IMAGE_MIME_TYPE_MISMATCH", WARNING, "An image moved into a .glb whose declared mimeType does not match its bytes; written with the bytes' type.";
    ImageTypeUnknown = "IMAGE_TYPE_UNKNOWN", WARNING, "An image whose type is not known; kept as a data: URI.";
    // Not the input's fault.
    BakedDataInvalid = "BAKED_DATA_INVALID", INPUT, "Baked animations handed to the writer are not what the writer accepts (library use).";
    Internal = "INTERNAL", INPUT, "An internal inconsistency; please report it.";
    InvalidInput = "INVALID_INPUT", INPUT, "Malformed input not yet given a more precise code.";
}

#[cfg(test)]
mod tests {
    use super::*;

    fn screaming(variant: &str) -> String {
        let mut s = String::new();
        for (i, c) in variant.chars().enumerate() {
            if c.is_ascii_uppercase() && i > 0 {
                s.push('_');
            }
            s.push(c.to_ascii_uppercase());
        }
        s
    }

    #[test]
    fn names_are_the_variants_in_screaming_snake_and_unique() {
        let mut seen = std::collections::BTreeSet::new();
        for &c in Code::ALL {
            assert_eq!(c.name(), screaming(&format!("{c:?}")), "{c:?}");
            assert!(seen.insert(c.name()), "{} twice", c.name());
            let m = c.meaning();
            assert!(m.ends_with('.') && !m.contains('\n'), "{}: {m}", c.name());
        }
    }
}
