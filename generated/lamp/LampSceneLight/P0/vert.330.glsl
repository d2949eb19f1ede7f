#version 330

layout(std140) uniform Globals
{
    layout(row_major) mat4 world;
    layout(row_major) mat4 viewProjection;
    vec3 worldLightPos;
    vec3 cameraPos;
    float lightPower;
    float lightBrightness;
    vec4 lightColor;
    vec4 lampColor;
    vec4 sceneLightColor;
    vec3 sceneLightDir;
    vec4 lantern_pixel_offset;
} globals;

layout(location = 0) in vec3 a_POSITION0;
layout(location = 8) in vec2 a_TEXCOORD0;
out vec2 v_TEXCOORD0;
out vec4 v_TEXCOORD1;
out vec3 v_TEXCOORD2;

mat4 spvWorkaroundRowMajor(mat4 wrap) { return wrap; }

void main()
{
    vec4 _202 = spvWorkaroundRowMajor(globals.world) * vec4(a_POSITION0, 1.0);
    vec4 _207 = _202 / vec4(_202.w);
    vec4 _223 = spvWorkaroundRowMajor(globals.viewProjection) * _207;
    vec2 _179 = globals.lantern_pixel_offset.xy * (vec2(1.0, 0.9921875) * _223.w) + _223.xy;
    vec4 _268 = _223;
    _268.x = _179.x;
    _268.y = _179.y;
    gl_Position = _268;
    v_TEXCOORD0 = a_TEXCOORD0;
    v_TEXCOORD1 = _207;
    v_TEXCOORD2 = normalize(globals.cameraPos - _207.xyz);
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

