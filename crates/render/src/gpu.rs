//! Finding a wgpu adapter without a window: Vulkan (lavapipe on a machine without a GPU) or
//! OpenGL through EGL.

use std::sync::{Arc, Mutex};

/// Which graphics API to use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum BackendChoice {
    /// Vulkan if an adapter is found there, else GL.
    #[default]
    Auto,
    /// Vulkan only.
    Vulkan,
    /// OpenGL (EGL) only.
    Gl,
}

impl BackendChoice {
    fn tries(self) -> &'static [wgpu::Backends] {
        match self {
            BackendChoice::Auto => &[wgpu::Backends::VULKAN, wgpu::Backends::GL],
            BackendChoice::Vulkan => &[wgpu::Backends::VULKAN],
            BackendChoice::Gl => &[wgpu::Backends::GL],
        }
    }
}

/// An adapter as `hand-render adapters` lists it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct AdapterSummary {
    /// The adapter's name (`llvmpipe (LLVM 15.0.6, 256 bits)` ...).
    pub name: String,
    /// The API (`Vulkan`, `Gl`).
    pub backend: String,
    /// `Cpu`, `DiscreteGpu`, `IntegratedGpu` ...
    pub device_type: String,
}

/// Why rendering could not start or finish.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// No adapter on the asked-for backends.
    #[error(
        "no graphics adapter found (backend {0:?}). A software one comes with Mesa: on Debian, \
         `apt-get install mesa-vulkan-drivers libvulkan1` (Vulkan, lavapipe) or `apt-get install libegl-mesa0` (GL)"
    )]
    NoAdapter(BackendChoice),
    /// No adapter's name contains the asked-for name.
    #[error("no graphics adapter's name contains `{name}`; found: {available}")]
    NoMatchingAdapter {
        /// The asked-for part of a name.
        name: String,
        /// The adapters there are.
        available: String,
    },
    /// The adapter refused a device.
    #[error("the graphics adapter refused a device")]
    Device(#[source] wgpu::RequestDeviceError),
    /// The frame does not fit the adapter's limits.
    #[error(
        "a {width}x{height} frame does not fit this adapter ({adapter}): {reason}; the largest frame of this shape that fits is {fit_width}x{fit_height}"
    )]
    FrameTooLarge {
        /// Asked-for width.
        width: u32,
        /// Asked-for height.
        height: u32,
        /// The adapter's name and backend.
        adapter: String,
        /// Which limit it exceeds.
        reason: String,
        /// The largest width that fits at the same aspect ratio.
        fit_width: u32,
        /// The matching height.
        fit_height: u32,
    },
    /// wgpu reported a validation or out-of-memory error, or lost the device.
    #[error("the graphics adapter failed: {0}")]
    Gpu(String),
    /// Waiting for the frame to be read back failed.
    #[error("reading the frame back failed")]
    Poll(#[source] wgpu::PollError),
    /// Mapping the readback buffer failed.
    #[error("reading the frame back failed")]
    Map(#[source] wgpu::BufferAsyncError),
    /// The mapped readback buffer could not be viewed.
    #[error("reading the frame back failed")]
    View(#[source] wgpu::MapRangeError),
}

fn instance(backends: wgpu::Backends) -> wgpu::Instance {
    wgpu::Instance::new(wgpu::InstanceDescriptor {
        backends,
        ..wgpu::InstanceDescriptor::new_without_display_handle()
    })
}

fn summary(adapter: &wgpu::Adapter) -> AdapterSummary {
    let info = adapter.get_info();
    AdapterSummary {
        name: info.name,
        backend: format!("{:?}", info.backend),
        device_type: format!("{:?}", info.device_type),
    }
}

/// Every adapter wgpu finds on Vulkan and GL.
pub fn list_adapters() -> Vec<AdapterSummary> {
    let backends = wgpu::Backends::VULKAN | wgpu::Backends::GL;
    pollster::block_on(instance(backends).enumerate_adapters(backends))
        .iter()
        .map(summary)
        .collect()
}

/// An opened adapter, device and queue.
pub struct Gpu {
    /// The adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// The first error wgpu reported outside any error scope, or the device's loss.
    failure: Arc<Mutex<Option<String>>>,
}

impl Gpu {
    /// Opens the first adapter of `choice`, preferring Vulkan under `Auto`; with `name`,
    /// the first whose name contains it (any case), so a machine with a GPU can still draw
    /// with lavapipe (`--adapter llvmpipe`). The device gets the adapter's own limits (not
    /// the downlevel defaults), so every frame size it can draw is allowed. Validation and
    /// out-of-memory errors and a lost device are caught and returned by [`Gpu::check`]
    /// instead of panicking.
    pub fn open(choice: BackendChoice, name: Option<&str>) -> Result<Self, RenderError> {
        for &backends in choice.tries() {
            let instance = instance(backends);
            let adapter = match name {
                Some(name) => {
                    let wanted = name.to_lowercase();
                    pollster::block_on(instance.enumerate_adapters(backends))
                        .into_iter()
                        .find(|a| a.get_info().name.to_lowercase().contains(&wanted))
                }
                None => {
                    let options = wgpu::RequestAdapterOptions {
                        power_preference: wgpu::PowerPreference::HighPerformance,
                        force_fallback_adapter: false,
                        compatible_surface: None,
                        apply_limit_buckets: false,
                    };
                    pollster::block_on(instance.request_adapter(&options)).ok()
                }
            };
            let Some(adapter) = adapter else {
                continue;
            };
            let descriptor = wgpu::DeviceDescriptor {
                label: Some("hand-render"),
                required_limits: adapter.limits(),
                ..Default::default()
            };
            let (device, queue) = pollster::block_on(adapter.request_device(&descriptor))
                .map_err(RenderError::Device)?;
            let failure = Arc::new(Mutex::new(None));
            let record = |failure: &Arc<Mutex<Option<String>>>, message: String| {
                let mut slot = failure.lock().unwrap_or_else(|p| p.into_inner());
                slot.get_or_insert(message);
            };
            let sink = failure.clone();
            device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
                record(&sink, e.to_string());
            }));
            let sink = failure.clone();
            device.set_device_lost_callback(move |reason, message| {
                // Dropping the device at exit is not a failure.
                if reason != wgpu::DeviceLostReason::Destroyed {
                    record(&sink, format!("the device was lost: {message}"));
                }
            });
            return Ok(Self {
                adapter,
                device,
                queue,
                failure,
            });
        }
        Err(match name {
            Some(name) => RenderError::NoMatchingAdapter {
                name: name.to_string(),
                available: list_adapters()
                    .iter()
                    .map(|a| format!("{} ({})", a.name, a.backend))
                    .collect::<Vec<_>>()
                    .join(", "),
            },
            None => RenderError::NoAdapter(choice),
        })
    }

    /// The adapter's name, backend and type.
    pub fn summary(&self) -> AdapterSummary {
        summary(&self.adapter)
    }

    /// The error wgpu has reported since the device opened, if any.
    pub fn check(&self) -> Result<(), RenderError> {
        let slot = self.failure.lock().unwrap_or_else(|p| p.into_inner());
        match slot.as_ref() {
            Some(message) => Err(RenderError::Gpu(message.clone())),
            None => Ok(()),
        }
    }

    /// Whether a `width` x `height` frame fits this device: each side within its texture
    /// limit and the readback buffer (rows padded to 256 bytes) within its buffer limit.
    /// The error names the largest frame of the same aspect ratio that fits.
    pub fn check_frame_size(&self, width: u32, height: u32) -> Result<(), RenderError> {
        let limits = self.device.limits();
        let max_side = limits.max_texture_dimension_2d;
        let max_bytes = limits.max_buffer_size;
        let reason = if width > max_side || height > max_side {
            format!("each side may be at most {max_side} pixels")
        } else if readback_bytes(width, height) > max_bytes {
            format!(
                "its readback buffer needs {} bytes, more than the {max_bytes} allowed",
                readback_bytes(width, height)
            )
        } else {
            return Ok(());
        };
        // Shrink both sides by one scale until the frame fits (sides rounded to the nearest
        // pixel, so 16385x16 becomes 16384x16, not 16384x15).
        let (w, h) = (f64::from(width), f64::from(height));
        let mut scale = (f64::from(max_side) / w.max(h)).min(1.0);
        let fits = |scale: f64| {
            let (fw, fh) = ((w * scale).round() as u32, (h * scale).round() as u32);
            fw.max(1) <= max_side && fh.max(1) <= max_side && readback_bytes(fw, fh) <= max_bytes
        };
        while scale > 0.0 && !fits(scale) {
            scale *= 0.99;
        }
        Err(RenderError::FrameTooLarge {
            width,
            height,
            adapter: format!(
                "{}, {:?}",
                self.adapter.get_info().name,
                self.adapter.get_info().backend
            ),
            reason,
            fit_width: ((w * scale).round() as u32).max(1),
            fit_height: ((h * scale).round() as u32).max(1),
        })
    }
}

/// The readback buffer a frame needs: RGBA8 rows padded to wgpu's copy alignment.
pub fn readback_bytes(width: u32, height: u32) -> u64 {
    padded_row_bytes(width) * u64::from(height)
}

/// One RGBA8 row of `width` pixels, padded to wgpu's copy alignment (bytes).
pub fn padded_row_bytes(width: u32) -> u64 {
    let align = u64::from(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    (u64::from(width) * 4).div_ceil(align) * align
}
