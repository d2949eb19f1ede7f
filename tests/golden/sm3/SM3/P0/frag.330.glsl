#version 330

uniform float lantern_upper_left;
#define lantern_ddy(x) (dFdy(x) * (lantern_upper_left != 0.0 ? 1.0 : -1.0))
layout(std140) uniform Globals
{
    layout(row_major) mat4 worldViewProj;
    vec4 lightPositions[4];
    vec4 lightColors[4];
    float lantern_lightCount;
    float heightScale;
    vec4 lantern_pixel_offset;
} globals;

uniform sampler2D heightSampler;

in vec3 v_TEXCOORD0;
in vec3 v_TEXCOORD1;
in vec2 v_TEXCOORD2;
layout(location = 0) out vec4 o_COLOR0;
int lightCount;

void main()
{
    lightCount = int(globals.lantern_lightCount);
    vec3 _243 = normalize(v_TEXCOORD1);
    vec4 _391;
    _391 = vec4(0.0, 0.0, 0.0, 1.0);
    for (int _390 = 0; _390 < lightCount; )
    {
        vec3 _256 = globals.lightPositions[_390].xyz - v_TEXCOORD0;
        vec3 _276 = _391.xyz + ((globals.lightColors[_390].xyz * clamp(dot(_243, normalize(_256)), 0.0, 1.0)) * (1.0 / (1.0 + dot(_256, _256))));
        vec4 _371 = _391;
        _371.x = _276.x;
        _371.y = _276.y;
        _371.z = _276.z;
        _391 = _371;
        _390++;
        continue;
    }
    vec3 _317 = _391.xyz + (texture(heightSampler, vec3(v_TEXCOORD2, 0.0).xy, 1.0).xyz * length(vec2(dFdx(v_TEXCOORD2.x), lantern_ddy(v_TEXCOORD2.y))));
    vec4 _379 = _391;
    _379.x = _317.x;
    _379.y = _317.y;
    _379.z = _317.z;
    vec3 _344 = _379.xyz + (textureLod(heightSampler, v_TEXCOORD2, 2.0).xyz * 0.100000001490116119384765625);
    vec4 _385 = _379;
    _385.x = _344.x;
    _385.y = _344.y;
    _385.z = _344.z;
    o_COLOR0 = _385;
}

