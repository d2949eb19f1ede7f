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

uniform sampler2D smp0;

in vec2 v_TEXCOORD0;
in vec4 v_TEXCOORD1;
in vec3 v_TEXCOORD2;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    vec3 _162 = v_TEXCOORD1.xyz - globals.worldLightPos;
    vec4 _178 = texture(smp0, v_TEXCOORD0);
    o_COLOR0 = (_178 * (dot(v_TEXCOORD2, normalize(_162)) * (1.0 - clamp(pow(length(_162), globals.lightPower) * globals.lightBrightness, 0.0, 1.0)))) * globals.lightColor + ((globals.lampColor * 0.5) * _178);
}

