//! Finding a wgpu adapter without a window: Vulkan (lavapipe on a machine without a GPU) or
//! OpenGL through EGL.

use std::fmt;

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
#[derive(Debug)]
#[non_exhaustive]
pub enum RenderError {
    /// No adapter on the asked-for backends.
    NoAdapter(BackendChoice),
    /// The adapter refused a device.
    Device(String),
    /// The settings do not fit the adapter.
    Unsupported(String),
    /// Reading the frame back failed.
    Readback(String),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::NoAdapter(choice) => write!(
                f,
                "no graphics adapter found (backend {choice:?}). A software one comes with Mesa: on Debian, \
                 `apt-get install mesa-vulkan-drivers libvulkan1` (Vulkan, lavapipe) or `apt-get install libegl-mesa0` (GL)"
            ),
            RenderError::Device(e) => write!(f, "the graphics adapter refused a device: {e}"),
            RenderError::Unsupported(e) => write!(f, "{e}"),
            RenderError::Readback(e) => write!(f, "reading the frame back failed: {e}"),
        }
    }
}

impl std::error::Error for RenderError {}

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
}

impl Gpu {
    /// Opens the first adapter of `choice`, preferring Vulkan under `Auto`.
    pub fn open(choice: BackendChoice) -> Result<Self, RenderError> {
        for &backends in choice.tries() {
            let instance = instance(backends);
            let options = wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: None,
                apply_limit_buckets: false,
            };
            let Ok(adapter) = pollster::block_on(instance.request_adapter(&options)) else {
                continue;
            };
            let descriptor = wgpu::DeviceDescriptor {
                label: Some("hand-render"),
                required_limits: wgpu::Limits::downlevel_defaults()
                    .using_resolution(adapter.limits()),
                ..Default::default()
            };
            let (device, queue) = pollster::block_on(adapter.request_device(&descriptor))
                .map_err(|e| RenderError::Device(e.to_string()))?;
            return Ok(Self {
                adapter,
                device,
                queue,
            });
        }
        Err(RenderError::NoAdapter(choice))
    }

    /// The largest texture side the device takes (pixels).
    pub fn max_texture_size(&self) -> u32 {
        self.device.limits().max_texture_dimension_2d
    }
}
