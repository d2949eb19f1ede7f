#version 120

uniform sampler2D diffuseSampler;
uniform sampler2D detailSampler;
uniform sampler2D normalSampler;
uniform samplerCube environmentSampler;
uniform sampler2D lookupSampler;

varying vec2 v_TEXCOORD0;
varying vec3 v_TEXCOORD1;
varying vec3 v_TEXCOORD2;

void main()
{
    vec4 _170 = texture2D(diffuseSampler, v_TEXCOORD0);
    gl_FragData[0] = (_170 * texture2D(detailSampler, v_TEXCOORD0 * 8.0) + (textureCube(environmentSampler, reflect(normalize(v_TEXCOORD2), normalize((v_TEXCOORD1 + (texture2D(normalSampler, v_TEXCOORD0).xyz * 2.0)) - vec3(1.0)))) * 0.25)) + (texture2D(lookupSampler, vec2(_170.x, 0.5)) * 0.100000001490116119384765625);
}

